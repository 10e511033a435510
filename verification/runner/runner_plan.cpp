// Planning a suite's jobs (runner_internal.hpp): the effective suite, each job's start,
// specification and planned row, the plan and its recomputation.
#include <walker/verification/runner/runner.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <walker/core/constants.hpp>
#include <walker/core/json_reader.hpp>
#include <walker/verification/runner/runner_internal.hpp>
#include <walker/verification/runner/version.hpp>

namespace walker::verify {

// The suite runs on any robot with at least two feet (the stance families put it down on
// them); a walker morphology always has them.
void detail::requireSuiteRobot(const model::Morphology& m) {
  if (m.footCount() < 2)
    throw std::invalid_argument("morphology " + m.name + " has " + std::to_string(m.footCount()) +
                                " foot: the suite needs a robot with at least two feet");
}

const Family& detail::findFamily(const Suite& s, const std::string& name) {
  for (const Family& f : s.families)
    if (f.name == name) return f;
  throw std::invalid_argument("suite " + s.name + ": no family named '" + name +
                              "' (the convergence studies start from 'stance')");
}

InitialState perturbedJoints(const model::Morphology& m, SplitMix64& rng, double dq, double dqdot) {
  InitialState x;
  const auto joints = m.joints();
  for (std::size_t k = 0; k < joints.size(); ++k)
    x.q.push_back(std::clamp(m.posture[k] + rng.uniform(-dq, dq), joints[k]->lower, joints[k]->upper));
  for (std::size_t k = 0; k < joints.size(); ++k) x.qdot.push_back(rng.uniform(-dqdot, dqdot));
  return x;
}

InitialState drawInitialState(const Family& f, const model::Morphology& m, SplitMix64& rng) {
  InitialState x = perturbedJoints(m, rng, f.joint_range, f.joint_rate);
  const double tilt = f.tilt_deg * kPi / 180;
  x.rpy[0] = rng.uniform(-tilt, tilt);
  x.rpy[1] = rng.uniform(-tilt, tilt);
  x.rpy[2] = rng.uniform(-kPi, kPi);
  for (double& w : x.w) w = rng.uniform(-f.base_rate, f.base_rate);
  for (double& v : x.v) v = rng.uniform(-f.base_speed, f.base_speed);
  x.lift = rng.uniform(f.lift_min, f.lift_max);
  return x;
}

RunSpec jobSpec(const Suite& suite, const model::Morphology& m, const Job& job,
                SplitMix64& rng) {
  const RunConfig& c = job.config;
  RunSpec spec = c.spec;
  spec.law = job.law;
  if (control::lawEntry(job.law).state.needs_budget) spec.pss_budget = c.law36_budget;
  spec.max_steps = suite.max_steps;
  spec.max_wall_seconds = suite.max_wall_seconds;
  spec.gains = configGains(suite, m, c);
  spec.law36 = suiteController(suite, m).law36;
  if (control::lawInfo(job.law).tracking) {
    // q_d = posture + a (sin(2π f t + φ) - sin φ), f and φ drawn per joint from the trial's
    // stream: the reference starts at the posture (where an equilibrium start stands every
    // foot on the ground) and moves from there.
    const int n = m.jointCount();
    Eigen::VectorXd q0(n), a(n), f(n), phi(n);
    for (int k = 0; k < n; ++k) {
      a[k] = c.track_amplitude ? *c.track_amplitude : suite.track_amplitude;
      f[k] = rng.uniform(suite.track_freq_min, suite.track_freq_max);
      phi[k] = rng.uniform(0, 2 * kPi);
      q0[k] = m.posture[k] - a[k] * std::sin(phi[k]);
    }
    spec.reference = std::make_shared<control::Sinusoids>(q0, a, f, phi);
  }
  return spec;
}

const Family& detail::jobFamily(const Suite& suite, const Job& job) {
  static const Family kMapFamily = [] {
    Family f;
    f.name = "map";
    return f;
  }();
  return job.study == Study::map ? kMapFamily : detail::findFamily(suite, job.family);
}

TrialRow plannedRow(const Suite& suite, const model::Morphology& morph, const Job& job) {
  const RunConfig& cfg = job.config;
  const Family& family = detail::jobFamily(suite, job);
  TrialRow row;
  row.job = job.index;
  row.suite = suite.name;
  row.master_seed = suite.master_seed;
  row.version = buildVersion();
  row.study = job.study;
  row.law = control::toString(job.law);
  row.law_origin = control::lawEntry(job.law).origin;
  row.mode = cfg.spec.mode;
  row.pss = cfg.spec.pss;
  row.eps = cfg.spec.eps;
  if (cfg.spec.mode == host::Mode::sampled) row.rate_hz = cfg.spec.rate_hz;
  row.integrator = effectiveIntegrator(cfg.spec);
  row.accuracy = cfg.spec.accuracy;
  row.tier = cfg.spec.tier;
  row.gaf = cfg.spec.tier == Tier::realistic ? cfg.spec.gaf : control::GafSource::exact;
  row.torque_scale = cfg.spec.torque_scale;
  row.mechanics = model::toString(cfg.spec.mechanics);
  row.start = toString(family.start);
  row.kp = cfg.kp ? *cfg.kp : kNaN;
  row.kd = cfg.kd ? *cfg.kd : kNaN;
  row.gains = gainsText(configGains(suite, morph, cfg), suiteController(suite, morph).law36);
  row.stiffness_scale = cfg.stiffness_scale;
  row.transition_velocity = cfg.transition_velocity ? *cfg.transition_velocity : kNaN;
  row.variant = toString(cfg.variant);
  row.family = job.family;
  row.trial = job.trial;
  row.seed = job.seed;
  row.settle = family.settle;
  if (job.falsify >= 0) {
    const FalsifySearch& f = suite.falsify.at(static_cast<std::size_t>(job.falsify));
    row.finding = enumToString(f.claim);
    row.experiment = f.experiment;
  }
  if (job.study != Study::map && job.experiment >= 0) {
    const Experiment& x = suite.experiments.at(static_cast<std::size_t>(job.experiment));
    row.experiment = x.name;
    row.finding = enumToString(x.claim);
    row.expect = enumToString(x.expect);
    row.isolates = x.isolates;
    row.if_holds = x.if_holds;
    row.if_fails = x.if_fails;
  }
  return row;
}

Plan makePlan(const Suite& suite, const model::Morphology& morph, const std::vector<Job>& jobs,
              const VerifyOptions& opt) {
  Plan p;
  p.suite = suite.name;
  p.master_seed = suite.master_seed;
  p.morphology = morph.name;
  p.morphology_digest = checksum(model::toJson(morph));
  p.shard = opt.shard;
  p.shards = opt.shards;
  nlohmann::ordered_json laws = nlohmann::ordered_json::array();
  for (control::LawId id : opt.laws) laws.push_back(control::toString(id));
  p.options = {{"suite", opt.suite},
               {"laws", laws},
               {"morphology", opt.morphology},
               {"trials", opt.trials},
               {"seed", opt.seed ? nlohmann::ordered_json(std::to_string(*opt.seed))
                                 : nlohmann::ordered_json(nullptr)},
               {"convergence", opt.convergence},
               {"controller", opt.controller}};
  for (const Job& j : jobs) p.jobs.push_back(planEntry(plannedRow(suite, morph, j)));
  p.digest = p.computeDigest();
  return p;
}

Suite effectiveSuite(const VerifyOptions& opt) {
  Suite s = loadSuite(opt.suite);
  if (!opt.morphology.empty()) s.morphology = opt.morphology;
  if (!opt.laws.empty()) {
    s.laws = opt.laws;
    std::vector<control::LawId> conv;
    for (auto id : s.convergence.laws)
      if (std::find(opt.laws.begin(), opt.laws.end(), id) != opt.laws.end()) conv.push_back(id);
    s.convergence.laws = conv;
  }
  if (!opt.laws.empty())
    for (Experiment& e : s.experiments) {
      std::vector<control::LawId> kept;
      for (auto id : e.laws)
        if (std::find(opt.laws.begin(), opt.laws.end(), id) != opt.laws.end()) kept.push_back(id);
      e.laws = kept;
    }
  if (opt.trials >= 0) {
    for (Family& f : s.families) f.trials = opt.trials;
    for (Experiment& e : s.experiments) e.trials = opt.trials;
  }
  if (opt.seed) s.master_seed = *opt.seed;
  if (!opt.morphology.empty()) s.morphology = opt.morphology;
  if (!opt.controller.empty()) {
    // verify --controller replaces the suite's controller (parsed for the robot later:
    // resolveController).
    s.controller_source = opt.controller;
    s.controller_text.clear();
    s.controller.reset();
    if (auto problem = json::readFile(opt.controller, "a readable controller JSON file",
                                      s.controller_text)) {
      json::ReadLog log;
      log.report(problem->path, problem->value, problem->expected);
      json::throwIfIssues(log, opt.controller, "controller file");
    }
  }
  if (!opt.convergence) s.convergence.laws.clear();
  return s;
}

std::optional<Plan> recomputePlan(const Plan& recorded, std::string& why) {
  try {
    const nlohmann::ordered_json& o = recorded.options;
    VerifyOptions opt;
    opt.suite = o.at("suite").get<std::string>();
    for (const auto& id : o.at("laws")) opt.laws.push_back(control::parseLawId(id.get<std::string>()));
    opt.morphology = o.at("morphology").get<std::string>();
    opt.trials = o.at("trials").get<int>();
    if (!o.at("seed").is_null()) opt.seed = std::stoull(o.at("seed").get<std::string>());
    opt.convergence = o.at("convergence").get<bool>();
    opt.controller = o.value("controller", "");
    opt.shard = recorded.shard;
    opt.shards = recorded.shards;
    Suite suite = effectiveSuite(opt);
    const model::Morphology morph = model::loadMorphology(suite.morphology);
    resolveController(suite, morph);
    return makePlan(suite, morph, planJobs(suite), opt);
  } catch (const std::exception& e) {
    why = e.what();
    return std::nullopt;
  }
}

}  // namespace walker::verify
