// Suite files.  Layout (every key required unless marked optional; unknown keys are
// errors):
//
//   {"name": "ci", "master_seed": 1, "morphology": "arachnid",
//    "laws": ["eq2", ...],   (a law id, or a selector from the law table: "paper:all"
//                           every law of the paper, "paper:passivity", "paper:lyapunov")
//    "run": {"duration": s, "output_interval": s, "integrator": "cpodes",
//            "accuracy": 1e-8, "mode": "continuous"|"sampled", "rate_hz": Hz,
//            "pss": "regularized"|"min-norm"|"paper", "eps": rad/s,
//            "pss_budget": N m (0 = none), "law36_budget": N m,
//            "max_steps": n, "max_wall_seconds": s,
//            optional: "tier": "ideal"|"realistic", "gaf": "exact"|"pads"|"encoder",
//                      "torque_scale": x},
//            optional in "run", a sweep entry or an experiment's "run" (the referee's
//            keys, docs/theory.md section 8): "mechanics": "compliant"|"fixed-base"|
//            "rotation-locked", "kp": N m/rad, "kd": N m s/rad (every joint),
//            "stiffness_scale": x, "transition_velocity": m/s,
//            "track_amplitude": rad (the tracking laws' sinusoids; 0: the posture)},
//    optional "sweep": [{"rate_hz": 250}, {"gaf": "pads"}, {"kd": 0.5}, ...] (a sweep entry
//            may also change "pss", "eps", "law36_budget"),
//    "families": [{"name": "stance", "trials": 8, "joint_range": rad, "tilt_deg": deg,
//                  "base_speed": m/s, "base_rate": rad/s, "joint_rate": rad/s,
//                  "lift": [min, max] m, optional "start": "touching"|"standing"|
//                  "equilibrium" (default touching; equilibrium needs tilt 0 and lift
//                  [0, 0]), optional "settle": s (the deficit is also reported from then
//                  on), optional "duration": s (the run's when absent),
//                  optional "laws": [...] (every law of the suite when absent)}, ...],
//    "tracking": {"amplitude": rad, "frequency": [min, max] Hz},
//    "gas": {"e_tol": rad, "u_tol": 1},
//    "expect": {"literal": ["eq.."], "gas": ["eq.."]},
//    "convergence": {"laws": [...], "trials": n, "duration": s,
//                    "eps": [...], "eps_integrator": "cpodes", "eps_accuracy": a,
//                    "rates": [...], "rate_pss": "paper", "rate_integrator": "rk-merson",
//                    "rate_accuracy": a},
//    optional "experiments": [{"name": "rotation-locked", "laws": [...], "family": "stance",
//                  "trials": n, "run": {changes: any key of a sweep entry, and "mode",
//                  "integrator", "accuracy", "duration", "variant": "none"|
//                  "damping-flipped"}, "claim": "literal"|"gas", "expect": "holds"|
//                  "fails"|"none", optional "deficit_at_most": J (expect holds, literal),
//                  "isolates": text, "if_holds": text, "if_fails": text}, ...],
//    optional "maps": [{"laws": [...], "kp": [lo, hi, n], "kd": [lo, hi, n]}] (log-spaced
//                  grids of every joint's gains, n in 1..50; the eigenvalues at each point,
//                  no simulation),
//    optional "falsify": [{"law": "eq22", "claim": "literal"|"gas", "family": "stance" or
//                  "experiment": "damped-regulation" (its run and family), "budget": n}]
//                  (walker falsify as a job of the suite: verification/runner/falsify.hpp),
//    optional "controller": "FILE" (a controller file, verification/simulation/controller_file.hpp,
//                  relative to the suite file) or {...} (one inline; parsed for the robot
//                  by resolveController, when its joint count is known)}
//
// Ranges (verification/simulation/run_limits.hpp; every value outside is reported with its JSON
// path): durations in [1e-3, 1e4] s with at most 1e7 output samples per run; accuracies in
// [1e-14, 1e-4]; control rates in [1, 1e6] Hz; eps in (0, 1e3] rad/s; budgets at most
// 1e4 N m; max_steps a whole number in [1, 1e12]; max_wall_seconds in (0, 604800];
// torque_scale in (0, 100]; trials whole numbers in [0, 100000] and the suite at most 1e6
// jobs; joint_range and the tracking amplitude at most pi rad, tilt_deg at most 90,
// base_speed 10 m/s, base_rate 100 rad/s, joint_rate 1000 rad/s, lift within [0, 1] m,
// tracking frequencies within [0, 100] Hz; e_tol in (0, pi], u_tol in (0, 1e3].  The suite
// and family names are safe names (core/safe_name.hpp); family names are unique.
#include <walker/verification/suite/suite.hpp>

#include <walker/controller/law_table.hpp>

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <optional>
#include <set>
#include <stdexcept>

#include <walker/core/constants.hpp>
#include <walker/core/json_reader.hpp>
#include <walker/verification/simulation/run_limits.hpp>

namespace walker::verify {

namespace {

using json::Json;
using json::ObjectReader;

// Typed readers over the shared strict JSON reader (core/json_reader.hpp).
// An enum by its names (core/enum_names.hpp); a name outside them is reported.
template <typename E>
E readEnum(ObjectReader& r, const std::string& key, E fallback) {
  std::string s;
  r.string(key, s);
  if (s.empty()) return fallback;
  try {
    return enumParse<E>(s);
  } catch (const std::invalid_argument&) {
    r.log().report(r.path(key), json::text(s), enumChoices<E>());
    return fallback;
  }
}

using json::Range;

namespace L = limits;
const Range kDuration{L::kMinDuration, L::kMaxDuration, true, "s"};
const Range kInterval{0, L::kMaxDuration, false, "s"};
const Range kAccuracy{L::kMinAccuracy, L::kMaxAccuracy, true,
                      "the gating tolerance 10 x accuracy x 1 J must stay below 1% of the "
                      "walker's m g h, about 0.9 J"};
const Range kRate{L::kMinRateHz, L::kMaxRateHz, true, "Hz"};
const Range kEps{0, 1e3, false, "rad/s"};
const Range kBudget{0, 1e4, false, "N m"};
const Range kBudgetOrZero{0, 1e4, true, "N m, 0 = none"};
const Range kWall{0, L::kMaxWallSeconds, false, "s, a week at most"};
const Range kTorqueScale{0, 100, false, "times the morphology's torque limits"};
const Range kAngle{0, kPi, true, "rad"};

/// Reads a number that must lie in `range`; a value outside is reported.
void bounded(ObjectReader& r, const std::string& key, double& out, const Range& range) {
  const std::size_t before = r.log().count();
  r.number(key, out);
  if (r.log().count() != before) return;  // missing or not a number: reported
  json::checkNumber(r.log(), r.path(key), out, range);
}

/// Reads a whole number in [lo, hi] (given as a JSON integer or a number like 2e6).
long wholeNumber(ObjectReader& r, const std::string& key, double lo, double hi, long fallback) {
  double x = fallback;
  const std::size_t before = r.log().count();
  r.number(key, x);
  if (r.log().count() != before) return fallback;
  const std::string expected =
      "a whole number in [" + json::bound(lo) + ", " + json::bound(hi) + "]";
  if (!(std::isfinite(x) && x == std::floor(x) && x >= lo && x <= hi)) {
    r.log().report(r.path(key), json::text(x), expected);
    return fallback;
  }
  return static_cast<long>(x);
}

/// Reads an integer count of trials in [0, kMaxTrials].
void trialCount(ObjectReader& r, const std::string& key, int& out) {
  const std::size_t before = r.log().count();
  r.integer(key, out);
  if (r.log().count() == before && !(out >= 0 && out <= L::kMaxTrials))
    r.log().report(r.path(key), std::to_string(out),
                   "an integer in [0, " + std::to_string(L::kMaxTrials) + "]");
}

std::vector<double> numbers(ObjectReader& r, const std::string& key, const Range& range) {
  std::vector<double> out;
  const Json* a = r.array(key, "an array of numbers");
  if (!a) return out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const Json& v = (*a)[i];
    if (!v.is_number() || !range.contains(v.get<double>()))
      r.log().report(json::childPath(r.path(key), i), json::text(v), range.expected());
    else
      out.push_back(v.get<double>());
  }
  return out;
}

/// Reads a safe name (core/safe_name.hpp).
void safeName(ObjectReader& r, const std::string& key, std::string& out) {
  const std::size_t before = r.log().count();
  r.string(key, out);
  if (r.log().count() == before && !isSafeName(out))
    r.log().report(r.path(key), json::text(out), std::string("a name of ") + kSafeNameRule);
}

/// At most kMaxOutputSamples output samples in `duration`: reported at the interval.
void outputSamples(json::ReadLog& log, const std::string& interval_path, double interval,
                   double duration, const std::string& duration_path) {
  if (!(interval > 0 && duration > 0 && std::isfinite(duration)) || log.isTainted(interval_path) ||
      log.isTainted(duration_path))
    return;
  if (duration / interval > L::kMaxOutputSamples)
    log.report(interval_path, json::text(interval),
               "an output interval >= " + json::bound(duration / L::kMaxOutputSamples) + " s (" +
                   duration_path + " / 1e7: at most 1e7 output samples per run)");
}

/// The laws a selector names, from the law table: "paper:all" every law of the paper,
/// "paper:passivity" and "paper:lyapunov" those whose claim is of that kind, in the list's
/// order (controller/laws/list.hpp); nullopt for a string that is no selector.
std::optional<std::vector<control::LawId>> lawSelector(const std::string& s) {
  using Kind = control::Claim::Kind;
  std::optional<Kind> kind;
  if (s == "paper:passivity") kind = Kind::passivity;
  else if (s == "paper:lyapunov") kind = Kind::lyapunov;
  else if (s != "paper:all") return std::nullopt;
  std::vector<control::LawId> out;
  for (control::LawId id : control::paperLaws())
    if (!kind || control::lawInfo(id).claim.kind == *kind) out.push_back(id);
  return out;
}

std::vector<control::LawId> lawList(ObjectReader& r, const std::string& key) {
  std::vector<control::LawId> out;
  const Json* a = r.array(key, "an array of law ids");
  if (!a) return out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const Json& v = (*a)[i];
    try {
      if (!v.is_string()) throw std::invalid_argument("not a string");
      const std::string name = v.get<std::string>();
      const auto selected = lawSelector(name);
      for (const control::LawId law :
           selected ? *selected : std::vector<control::LawId>{control::parseLawId(name)}) {
        if (std::find(out.begin(), out.end(), law) != out.end()) {
          r.log().report(json::childPath(r.path(key), i), json::text(v),
                         "each law once (its trials would count twice)");
          continue;
        }
        out.push_back(law);
      }
    } catch (const std::invalid_argument&) {
      std::string known;
      for (const std::string& name : control::lawNames())
        known += (known.empty() ? "" : ", ") + name;
      r.log().report(json::childPath(r.path(key), i), json::text(v),
                     "a law id (built in or registered): " + known +
                         ", or paper:all, paper:passivity, paper:lyapunov");
    }
  }
  return out;
}

void range(ObjectReader& r, const std::string& key, double& lo, double& hi, double max,
           const char* unit) {
  const std::size_t before = r.log().count();
  r.limits(key, lo, hi);
  if (r.log().count() != before) return;
  if (!(lo >= 0 && hi >= lo && hi <= max))
    r.log().report(r.path(key), "[" + json::text(lo) + "," + json::text(hi) + "]",
                   "[min, max] with 0 <= min <= max <= " + json::bound(max) + " (" + unit + ")");
}

/// An error-controlled integrator: a suite's checks gate, and a fixed-step integrator's
/// error has no bound (rk-merson-fixed's step-doubling estimate falls short where a foot
/// touches down, docs/theory.md section 5.3; semi-explicit-euler2 and semi-explicit-euler
/// have no estimate at all).
sim::IntegratorKind integrator(ObjectReader& r, const std::string& key) {
  const sim::IntegratorKind k = readEnum(r, key, sim::IntegratorKind::cpodes);
  if (sim::isErrorControlled(k)) return k;
  r.log().report(r.path(key), json::text(sim::toString(k)),
                 "an error-controlled integrator (cpodes, rk-merson or rk3): a suite's checks "
                 "gate, and a fixed-step integrator's error has no bound");
  return sim::IntegratorKind::cpodes;
}

control::PssForm pssForm(ObjectReader& r, const std::string& key) {
  return readEnum(r, key, control::PssForm::regularized);
}

/// Where a run configuration is read: the suite's `run`, a sweep entry (changes to it), or
/// an experiment's `run` (changes that may also set the mode, integrator, accuracy,
/// duration and a variant).
enum class RunKeys { run, sweep, experiment };

/// An optional positive number in `range`, set into `out` when present.
void optionalBounded(ObjectReader& r, const std::string& key, std::optional<double>& out,
                     const Range& range) {
  if (!r.has(key)) return;
  double x = 0;
  bounded(r, key, x, range);
  out = x;
}

// The optional keys of a run configuration, and (in a sweep entry or an experiment) the
// keys `run` has already read that they may change.
void readRunOptional(ObjectReader& r, RunConfig& c, RunKeys keys) {
  if (r.has("tier")) c.spec.tier = readEnum(r, "tier", Tier::ideal);
  if (r.has("gaf")) c.spec.gaf = readEnum(r, "gaf", control::GafSource::encoder);
  if (r.has("torque_scale")) bounded(r, "torque_scale", c.spec.torque_scale, kTorqueScale);
  if (r.has("mechanics")) c.spec.mechanics = readEnum(r, "mechanics", model::Mechanics::compliant);
  optionalBounded(r, "kp", c.kp, {0, 1e4, false, "N m/rad, every joint"});
  optionalBounded(r, "kd", c.kd, {0, 1e3, false, "N m s/rad, every joint"});
  if (r.has("stiffness_scale"))
    bounded(r, "stiffness_scale", c.stiffness_scale,
            {1e-3, 1e4, true, "times the morphology's contact stiffness"});
  optionalBounded(r, "transition_velocity", c.transition_velocity, {0, 100, false, "m/s"});
  if (r.has("track_amplitude")) {
    double a = 0;
    bounded(r, "track_amplitude", a, kAngle);
    c.track_amplitude = a;
  }
  if (keys != RunKeys::run) {
    if (r.has("law36_budget")) bounded(r, "law36_budget", c.law36_budget, kBudget);
    if (r.has("rate_hz")) bounded(r, "rate_hz", c.spec.rate_hz, kRate);
    if (r.has("pss")) c.spec.pss = pssForm(r, "pss");
    if (r.has("eps")) bounded(r, "eps", c.spec.eps, kEps);
  }
  if (keys == RunKeys::experiment) {
    if (r.has("mode")) c.spec.mode = readEnum(r, "mode", host::Mode::continuous);
    if (r.has("integrator")) c.spec.integrator = integrator(r, "integrator");
    if (r.has("accuracy")) bounded(r, "accuracy", c.spec.accuracy, kAccuracy);
    if (r.has("duration")) bounded(r, "duration", c.spec.duration, kDuration);
    if (r.has("variant")) c.variant = readEnum(r, "variant", Variant::none);
  }
  if (c.spec.tier == Tier::realistic && c.spec.mode != host::Mode::sampled)
    r.log().report(r.path("tier"), json::text(toString(c.spec.tier)),
                   "sampled mode for the realistic tier");
}

void readSweep(ObjectReader& root, Suite& s) {
  if (!root.has("sweep")) return;
  const Json* a = root.array("sweep", "an array of run changes");
  if (!a) return;
  for (std::size_t i = 0; i < a->size(); ++i) {
    ObjectReader r(&(*a)[i], json::childPath(root.path("sweep"), i), root.log());
    RunConfig c = s.run;
    readRunOptional(r, c, RunKeys::sweep);
    s.sweep.push_back(c);
  }
}

void readRun(ObjectReader r, Suite& s) {
  RunConfig& c = s.run;
  bounded(r, "duration", c.spec.duration, kDuration);
  bounded(r, "output_interval", c.spec.output_interval, kInterval);
  outputSamples(r.log(), r.path("output_interval"), c.spec.output_interval, c.spec.duration,
                r.path("duration"));
  c.spec.integrator = integrator(r, "integrator");
  bounded(r, "accuracy", c.spec.accuracy, kAccuracy);
  c.spec.mode = readEnum(r, "mode", host::Mode::continuous);
  bounded(r, "rate_hz", c.spec.rate_hz, kRate);
  c.spec.pss = pssForm(r, "pss");
  bounded(r, "eps", c.spec.eps, kEps);
  bounded(r, "pss_budget", c.spec.pss_budget, kBudgetOrZero);
  bounded(r, "law36_budget", c.law36_budget, kBudget);
  readRunOptional(r, c, RunKeys::run);
  s.max_steps = wholeNumber(r, "max_steps", 1, L::kMaxSteps, s.max_steps);
  bounded(r, "max_wall_seconds", s.max_wall_seconds, kWall);
}

void readFamilies(ObjectReader& root, Suite& s) {
  const Json* a = root.array("families", "an array of families");
  if (!a) return;
  for (std::size_t i = 0; i < a->size(); ++i) {
    ObjectReader r(&(*a)[i], json::childPath(root.path("families"), i), root.log());
    Family f;
    safeName(r, "name", f.name);
    for (const Family& other : s.families)
      if (other.name == f.name && !f.name.empty()) {
        r.log().report(r.path("name"), json::text(f.name), "a unique family name");
        break;
      }
    trialCount(r, "trials", f.trials);
    bounded(r, "joint_range", f.joint_range, kAngle);
    bounded(r, "tilt_deg", f.tilt_deg, {0, 90, true, "deg"});
    bounded(r, "base_speed", f.base_speed, {0, 10, true, "m/s"});
    bounded(r, "base_rate", f.base_rate, {0, 100, true, "rad/s"});
    bounded(r, "joint_rate", f.joint_rate, {0, 1000, true, "rad/s"});
    range(r, "lift", f.lift_min, f.lift_max, 1, "m");
    if (r.has("start")) f.start = readEnum(r, "start", Start::touching);
    // (A tilt or lift that was refused already is not reported again here.)
    if (f.start == Start::equilibrium && !r.log().isTainted(r.path("tilt_deg")) &&
        !r.log().isTainted(r.path("lift")) && (f.tilt_deg != 0 || f.lift_max != 0))
      r.log().report(r.path("start"), json::text("equilibrium"),
                     "tilt_deg 0 and lift [0, 0] with an equilibrium start (the base is "
                     "re-seated on its feet)");
    if (r.has("settle")) bounded(r, "settle", f.settle, {0, L::kMaxDuration, true, "s"});
    if (r.has("duration")) bounded(r, "duration", f.duration, kDuration);
    if (r.has("laws")) f.laws = lawList(r, "laws");
    s.families.push_back(f);
  }
}

void readConvergence(ObjectReader r, Suite& s) {
  Convergence& c = s.convergence;
  c.laws = lawList(r, "laws");
  trialCount(r, "trials", c.trials);
  bounded(r, "duration", c.duration, kDuration);
  outputSamples(r.log(), "/run/output_interval", s.run.spec.output_interval, c.duration,
                r.path("duration"));
  c.eps = numbers(r, "eps", kEps);
  c.eps_integrator = integrator(r, "eps_integrator");
  bounded(r, "eps_accuracy", c.eps_accuracy, kAccuracy);
  c.rates = numbers(r, "rates", kRate);
  c.rate_pss = pssForm(r, "rate_pss");
  c.rate_integrator = integrator(r, "rate_integrator");
  bounded(r, "rate_accuracy", c.rate_accuracy, kAccuracy);
}

void readExperiments(ObjectReader& root, Suite& s) {
  if (!root.has("experiments")) return;
  const Json* a = root.array("experiments", "an array of experiments");
  if (!a) return;
  for (std::size_t i = 0; i < a->size(); ++i) {
    ObjectReader r(&(*a)[i], json::childPath(root.path("experiments"), i), root.log());
    Experiment e;
    safeName(r, "name", e.name);
    for (const Experiment& other : s.experiments)
      if (other.name == e.name && !e.name.empty()) {
        r.log().report(r.path("name"), json::text(e.name), "a unique experiment name");
        break;
      }
    e.laws = lawList(r, "laws");
    r.string("family", e.family);
    if (!e.family.empty() &&
        std::none_of(s.families.begin(), s.families.end(),
                     [&](const Family& f) { return f.name == e.family; }))
      r.log().report(r.path("family"), json::text(e.family), "the name of one of the suite's families");
    trialCount(r, "trials", e.trials);
    e.run = s.run;
    ObjectReader run = r.object("run");
    const bool own_duration = run.has("duration");
    readRunOptional(run, e.run, RunKeys::experiment);
    run.finish();
    // The duration: the experiment's own, else its family's, else the run's.
    for (const Family& f : s.families)
      if (f.name == e.family && f.duration > 0 && !own_duration) e.run.spec.duration = f.duration;
    e.claim = readEnum(r, "claim", Finding::literal);
    e.expect = readEnum(r, "expect", Expectation::none);
    if (r.has("deficit_at_most")) {
      bounded(r, "deficit_at_most", e.deficit_at_most, {0, 1e3, false, "J"});
      if (e.expect != Expectation::holds || e.claim != Finding::literal)
        r.log().report(r.path("deficit_at_most"), json::text(e.deficit_at_most),
                       "no bound unless expect is holds and claim literal");
    }
    r.string("isolates", e.isolates);
    r.string("if_holds", e.if_holds);
    r.string("if_fails", e.if_fails);
    if (e.run.variant != Variant::none && e.expect == Expectation::holds)
      r.log().report(r.path("expect"), json::text("holds"),
                     "fails or none with a variant (a law made wrong on purpose)");
    s.experiments.push_back(e);
  }
}

/// [lo, hi, n]: a log-spaced grid of gains.
void grid(ObjectReader& r, const std::string& key, double& lo, double& hi, int& n, double max) {
  const Json* a = r.array(key, "[lo, hi, n]");
  if (!a) return;
  const bool ok = a->size() == 3 && (*a)[0].is_number() && (*a)[1].is_number() &&
                  (*a)[2].is_number_integer() && (*a)[0].get<double>() > 0 &&
                  (*a)[0].get<double>() <= (*a)[1].get<double>() && (*a)[1].get<double>() <= max &&
                  (*a)[2].get<int>() >= 1 && (*a)[2].get<int>() <= 50;
  if (!ok) {
    r.log().report(r.path(key), json::text(*a),
                   "[lo, hi, n] with 0 < lo <= hi <= " + json::bound(max) + " and n in 1..50");
    return;
  }
  lo = (*a)[0].get<double>();
  hi = (*a)[1].get<double>();
  n = (*a)[2].get<int>();
}

void readMaps(ObjectReader& root, Suite& s) {
  if (!root.has("maps")) return;
  const Json* a = root.array("maps", "an array of stability maps");
  if (!a) return;
  for (std::size_t i = 0; i < a->size(); ++i) {
    ObjectReader r(&(*a)[i], json::childPath(root.path("maps"), i), root.log());
    StabilityMap m;
    const std::vector<control::LawId> law = lawList(r, "laws");
    grid(r, "kp", m.kp_lo, m.kp_hi, m.kp_n, 1e4);
    grid(r, "kd", m.kd_lo, m.kd_hi, m.kd_n, 1e3);
    for (control::LawId id : law) {
      m.law = id;
      s.maps.push_back(m);
    }
  }
}

void readFalsify(ObjectReader& root, Suite& s) {
  if (!root.has("falsify")) return;
  const Json* a = root.array("falsify", "an array of falsification searches");
  if (!a) return;
  for (std::size_t i = 0; i < a->size(); ++i) {
    ObjectReader r(&(*a)[i], json::childPath(root.path("falsify"), i), root.log());
    FalsifySearch f;
    std::string law;
    r.string("law", law);
    try {
      f.law = control::parseLawId(law);
    } catch (const std::invalid_argument&) {
      r.log().report(r.path("law"), json::text(law), "a law id (walker laws)");
    }
    f.claim = readEnum(r, "claim", Finding::literal);
    if (r.has("experiment")) {
      r.string("experiment", f.experiment);
      const auto x = std::find_if(s.experiments.begin(), s.experiments.end(),
                                  [&](const Experiment& e) { return e.name == f.experiment; });
      if (x == s.experiments.end())
        r.log().report(r.path("experiment"), json::text(f.experiment),
                       "the name of one of the suite's experiments");
      else
        f.family = x->family;
    } else {
      r.string("family", f.family);
      if (std::none_of(s.families.begin(), s.families.end(),
                       [&](const Family& x) { return x.name == f.family; }))
        r.log().report(r.path("family"), json::text(f.family),
                       "the name of one of the suite's families");
    }
    trialCount(r, "budget", f.budget);
    if (f.budget < 1)
      r.log().report(r.path("budget"), std::to_string(f.budget), "at least 1 simulation");
    r.finish();
    s.falsify.push_back(f);
  }
}

}  // namespace

RunSpec RunConfig::suiteDefaults() {
  RunSpec spec;
  spec.duration = 1.0;
  spec.output_interval = 0.01;
  spec.integrator = sim::IntegratorKind::cpodes;
  spec.accuracy = 1e-8;
  spec.mode = host::Mode::continuous;
  return spec;
}

Suite parseSuite(const std::string& json_text, const std::string& source) {
  json::ReadLog log;
  Json j;
  if (auto issue = json::parse(json_text, j))
    log.report(issue->path, issue->value, issue->expected);
  Suite s;
  if (log.count() == 0) {
    ObjectReader root(&j, "", log);
    safeName(root, "name", s.name);
    if (const Json* seed = root.get("master_seed", "an unsigned integer")) {
      if (seed->is_number_unsigned())
        s.master_seed = seed->get<std::uint64_t>();
      else
        log.report("/master_seed", json::text(*seed), "an unsigned integer");
    }
    root.string("morphology", s.morphology);
    s.laws = lawList(root, "laws");
    readRun(root.object("run"), s);
    readSweep(root, s);
    readFamilies(root, s);
    {
      ObjectReader t = root.object("tracking");
      bounded(t, "amplitude", s.track_amplitude, kAngle);
      range(t, "frequency", s.track_freq_min, s.track_freq_max, 100, "Hz");
    }
    {
      ObjectReader g = root.object("gas");
      bounded(g, "e_tol", s.e_tol, {0, kPi, false, "rad"});
      bounded(g, "u_tol", s.u_tol, {0, 1e3, false, ""});
    }
    {
      ObjectReader e = root.object("expect");
      for (auto id : lawList(e, "literal")) s.expect_literal.insert(id);
      for (auto id : lawList(e, "gas")) s.expect_gas.insert(id);
    }
    readConvergence(root.object("convergence"), s);
    readExperiments(root, s);
    readMaps(root, s);
    readFalsify(root, s);
    if (root.has("controller")) {
      const Json* c = root.get("controller", "a path or a controller object");
      if (c->is_string() && !c->get<std::string>().empty()) {
        s.controller_source = c->get<std::string>();  // a path: loadSuite reads it
      } else if (c->is_object()) {
        s.controller_text = c->dump();
        s.controller_source = source + " /controller";
      } else {
        log.report("/controller", json::text(*c),
                   "a controller file's path (relative to the suite file) or an inline "
                   "controller object (README.md, controller files)");
      }
    }
    root.finish();
    if (log.count() == 0 && plannedJobCount(s) > L::kMaxJobs)
      log.report("", "<a plan of " + json::bound(plannedJobCount(s)) + " jobs>",
                 "a suite of at most 1e6 jobs (configurations x laws x trials, the "
                 "convergence studies, the experiments and the maps)");
  }
  json::throwIfIssues(log, source, "suite file");
  return s;
}

}  // namespace walker::verify
