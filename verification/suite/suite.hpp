// A verification suite: which laws, how to run them, the random initial-state families,
// the convergence studies, and what each law is expected to satisfy.  Suites are JSON
// files (the compiled-in `ci`, `full` and `realistic` are verification/suites/<name>.json).
//
// Trials are seeded from one master seed: trial k of a family uses the (k+1)-th output
// of a SplitMix64 generator seeded with the master seed, so that a trial's result
// depends neither on the thread count nor on sharding (docs/theory.md section 5).
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <walker/controller/laws.hpp>
#include <walker/controller/simbody/host.hpp>
#include <walker/core/split_mix64.hpp>
#include <walker/verification/simulation/controller_file.hpp>
#include <walker/verification/simulation/run_spec.hpp>
#include <walker/verification/simulation/simulation.hpp>
#include <walker/verification/suite/study.hpp>

namespace walker::verify {

/// The seed of trial k: the (k+1)-th output of SplitMix64(master).
std::uint64_t trialSeed(std::uint64_t master, std::uint64_t k);
/// The master of one stream of trials: the first output of SplitMix64(master XOR
/// FNV-1a-64(key)), key "<study>/<family>" ("main/stance", "eps/stance", "experiment/
/// <name>/<family>").  Trial k of the stream is trialSeed(streamSeed(...), k): seeds are
/// distinct across trials, families, studies and experiments, equal across laws (trial k
/// of two laws starts from the same state: a paired comparison), and independent of the
/// laws filter, threads and shards.
std::uint64_t streamSeed(std::uint64_t master, const std::string& key);

/// A named variant of a law for a negative control: the law with one term made wrong on
/// purpose, so that a finding must come out as a failure (docs/theory.md section 8.4).
/// damping_flipped: the law evaluated with -K_D (its ledger's D_j too, so that the law's
/// balance still closes).  Only in a suite's experiments.
enum class Variant { none, damping_flipped };
constexpr EnumNames<Variant, 2> enumNames(Variant) {
  return {"variant", {{{Variant::none, "none"}, {Variant::damping_flipped, "damping-flipped"}}}};
}
inline const char* toString(Variant v) { return enumToString(v); }

/// A family of random initial states (docs/theory.md section 5).  Angles in rad unless noted.
struct Family {
  std::string name;
  int trials = 0;
  double joint_range = 0.05;  ///< joint angles within ±range of the set point (clamped to limits)
  double tilt_deg = 3;        ///< roll and pitch within ±tilt [deg]; yaw uniform
  double base_speed = 0.1;    ///< base velocity components within ± [m/s]
  double base_rate = 0.3;     ///< base angular velocity components within ± [rad/s]
  double joint_rate = 1.0;    ///< joint rates within ± [rad/s]
  double lift_min = 0, lift_max = 0;  ///< lowest foot this high above touching [m]
  /// Where its trials start (run_spec.hpp): touching (the lowest foot just touching, lifted
  /// by lift), standing (pressed in), or the law's equilibrium (the joints offset within
  /// ±joint_range and the base re-seated on its feet; tilt and lift must be 0).
  Start start = Start::touching;
  /// The literal deficit is also reported from this time on, after the start has settled [s].
  double settle = 0;
  double duration = 0;        ///< trial length [s]; 0: the run configuration's
  std::vector<control::LawId> laws;  ///< the laws it runs; empty: every law of the suite
};

/// How one configuration runs (the main trials, or one point of a convergence study): the
/// run specification its jobs share, and the suite's own settings, which jobSpec resolves
/// for each job (runner_plan.cpp).
struct RunConfig {
  /// What every job of the configuration runs with: duration, output_interval, integrator
  /// (always set: a suite names an error-controlled one), accuracy, mode, rate_hz, pss, eps,
  /// pss_budget (every law that needs no budget; 0 = none), tier ("ideal": exact
  /// measurement, no actuator limits; "realistic": sensors, the GAF source, torque and
  /// speed limits scaled by torque_scale, sampled mode only) and mechanics (the robot
  /// itself, or a referee's control).  The law, gains, reference, (36)'s parameters and the
  /// step and wall limits are each job's, set by jobSpec.
  RunSpec spec = suiteDefaults();
  double law36_budget = 1.5;  ///< the PSS budget of a law that needs one ((36)) [N m]
  /// Every joint's K_P [N m/rad] and K_D [N m s/rad]; none: the suite's controller's.
  std::optional<double> kp, kd;
  double stiffness_scale = 1.0;  ///< x the morphology's contact stiffness
  /// The tracking laws' sinusoid amplitude [rad]; none: the suite's (0: q_d stays at the
  /// posture, a regulation problem for a tracking law).
  std::optional<double> track_amplitude;
  std::optional<double> transition_velocity;  ///< the Stribeck transition velocity [m/s]
  Variant variant = Variant::none;  ///< experiments only

  /// A suite's run before its file is read: 1 s, CPodes at 1e-8, continuous, 10 ms rows.
  static RunSpec suiteDefaults();
};

/// What an experiment's claim is, and what it must come out as.
enum class Finding { literal, gas };
constexpr EnumNames<Finding, 2> enumNames(Finding) {
  return {"claim", {{{Finding::literal, "literal"}, {Finding::gas, "gas"}}}};
}
enum class Expectation { none, holds, fails };
constexpr EnumNames<Expectation, 3> enumNames(Expectation) {
  return {"expect",
          {{{Expectation::none, "none"}, {Expectation::holds, "holds"},
            {Expectation::fails, "fails"}}}};
}

/// A map of the linearized closed loop's dominant eigenvalue over a grid of K_P x K_D
/// (log-spaced), for one law at the suite's run configuration: jobs of study "map", no
/// simulation (docs/theory.md section 8.3).
struct StabilityMap {
  control::LawId law = control::LawId::eq27;
  double kp_lo = 0.5, kp_hi = 20, kd_lo = 0.01, kd_hi = 1;
  int kp_n = 6, kd_n = 6;
};

/// An experiment (docs/theory.md section 8.4): the suite's run with some keys changed (the
/// mechanics, the gains, the contact, ε, the mode, a variant), on trials of one family,
/// for some laws.  With an expectation it is a control that gates: a positive control
/// (the paper's assumptions hold, so a right law's claim must hold) or a negative one (the
/// finding must come out as a failure).  Without one it is a decisive experiment the
/// report cites: what it isolates, and the conclusion if the claim holds there or fails.
struct Experiment {
  std::string name;
  std::vector<control::LawId> laws;
  std::string family;
  int trials = 1;
  RunConfig run;
  Finding claim = Finding::literal;
  Expectation expect = Expectation::none;
  /// expect holds, claim literal: the literal deficit at most this [J] (the claim's
  /// O(ε T) part, derived in the suite file's words); NaN: within the literal check's
  /// own tolerance.
  double deficit_at_most = std::numeric_limits<double>::quiet_NaN();
  std::string isolates;           ///< what it switches off, locks or sweeps, in words
  std::string if_holds, if_fails; ///< the conclusion in each case, in words
};

/// A search of `walker falsify` run as a job of the suite (study "falsify"): the start in
/// a family's box (or an experiment's run and family) that minimises a law's claim's
/// robustness, at `budget` simulations, beside random sampling at the same budget
/// (verification/runner/falsify.hpp).  Seeded from the job's stream "falsify/<family>".
struct FalsifySearch {
  control::LawId law = control::LawId::eq22;
  Finding claim = Finding::literal;
  std::string family;      ///< the family's box (the experiment's family with one)
  std::string experiment;  ///< "" : the suite's run; else that experiment's run
  int budget = 200;        ///< simulations per method
};

struct Convergence {
  std::vector<control::LawId> laws;  ///< empty: none
  int trials = 1;
  double duration = 0.5;
  std::vector<double> eps;           ///< continuous mode, regularized PSS
  sim::IntegratorKind eps_integrator = sim::IntegratorKind::cpodes;
  double eps_accuracy = 1e-8;
  std::vector<double> rates;         ///< sampled mode [Hz]
  control::PssForm rate_pss = control::PssForm::paper;
  sim::IntegratorKind rate_integrator = sim::IntegratorKind::rk_merson;
  double rate_accuracy = 1e-6;
};

struct Suite {
  std::string name;
  std::uint64_t master_seed = 1;
  std::string morphology = "arachnid";
  std::vector<control::LawId> laws;
  RunConfig run;
  /// More configurations of the main trials, each `run` with some keys changed (rate_hz,
  /// gaf, torque_scale, pss, eps): a sweep, reported as one group per configuration.
  std::vector<RunConfig> sweep;
  std::vector<Family> families;
  /// Tracking laws: q_d = posture + a (sin(2π f t + φ) - sin φ), a [rad]: from the posture.
  double track_amplitude = 0.05;
  double track_freq_min = 0.5, track_freq_max = 1.5;  ///< [Hz]
  double e_tol = 0.02, u_tol = 0.05;        ///< GAS bounds
  std::set<control::LawId> expect_literal;  ///< laws whose literal claim gates
  std::set<control::LawId> expect_gas;      ///< laws whose GAS gates
  long max_steps = 5'000'000;
  double max_wall_seconds = 300;
  Convergence convergence;
  std::vector<Experiment> experiments;
  std::vector<StabilityMap> maps;
  std::vector<FalsifySearch> falsify;
  /// The controller file (verification/simulation/controller_file.hpp) every job runs with, as JSON
  /// text, and where it came from (for messages): the suite's "controller" key (a path
  /// relative to the suite file, or an inline object) or verify --controller.  Empty: the
  /// robot's default gains (defaultController).  A job's "kp"/"kd" replace its K_P/K_D.
  std::string controller_text, controller_source;
  /// The controller parsed for the suite's robot (resolveController); none: not yet.
  std::optional<ControllerFile> controller;
};

/// Parses the suite's controller for robot `m` (its joint count) into suite.controller:
/// controller_text, else defaultController(m).  Throws std::invalid_argument naming the
/// source and every bad field's JSON path.
void resolveController(Suite& suite, const model::Morphology& m);
/// The suite's controller for `m`: suite.controller when resolved, else as resolveController.
ControllerFile suiteController(const Suite& suite, const model::Morphology& m);
/// The gains of a job with configuration `c`: the suite's controller's, with the
/// configuration's kp and kd (every joint) when it sets them.
control::Gains configGains(const Suite& suite, const model::Morphology& m, const RunConfig& c);

/// Parses a suite file's JSON text; throws std::invalid_argument listing every problem
/// with its JSON path.
Suite parseSuite(const std::string& json_text, const std::string& source);
/// A compiled-in suite (suiteNames(): ci, full, realistic) or a file path.
Suite loadSuite(const std::string& name_or_path);
/// How many jobs planJobs(s) makes, computed without making them (a double: no overflow).
double plannedJobCount(const Suite& s);
/// The compiled-in suites' names.
std::vector<std::string> suiteNames();
/// The JSON text of a compiled-in suite; throws std::invalid_argument for another name.
std::string loadSuiteText(const std::string& name);

/// One unit of work: a law on one initial state under one configuration.
struct Job {
  int index = 0;              ///< position in the plan (the global job number)
  Study study = Study::main;
  int experiment = -1;        ///< index into Suite::experiments (study "experiment")
  int falsify = -1;           ///< index into Suite::falsify (study "falsify")
  control::LawId law = control::LawId::eq22;
  RunConfig config;
  std::string family;
  int trial = 0;
  std::uint64_t seed = 0;
};

/// Every job of the suite, in a fixed order: main trials (configuration, law, family,
/// trial), then the convergence studies (law, ε ..., rate ..., trial), then the experiments
/// (experiment, law, trial), then the maps (map, K_P, K_D: the gains in the job's config),
/// then the falsification searches (one job each).
std::vector<Job> planJobs(const Suite& suite);

}  // namespace walker::verify
