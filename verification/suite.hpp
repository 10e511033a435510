// A verification suite: which laws, how to run them, the random initial-state families,
// the convergence studies, and what each law is expected to satisfy.  Suites are JSON
// files (the compiled-in `ci`, `full` and `realistic` are verification/suites/<name>.json).
//
// Trials are seeded from one master seed: trial k of a family uses the (k+1)-th output
// of a SplitMix64 generator seeded with the master seed, so that a trial's result
// depends neither on the thread count nor on sharding (docs/theory.md section 5).
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <walker/controller/laws.hpp>
#include <walker/controller/simbody/host.hpp>
#include <walker/verification/run_spec.hpp>
#include <walker/verification/simulation.hpp>
#include <walker/verification/split_mix64.hpp>

namespace walker::verify {

/// The seed of trial k: the (k+1)-th output of SplitMix64(master).
std::uint64_t trialSeed(std::uint64_t master, std::uint64_t k);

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
  double duration = 0;        ///< trial length [s]; 0: the run configuration's
  std::vector<control::LawId> laws;  ///< the laws it runs; empty: every law of the suite
};

/// How one configuration runs (the main trials, or one point of a convergence study).
struct RunConfig {
  double duration = 1.0;
  double output_interval = 0.01;
  sim::IntegratorKind integrator = sim::IntegratorKind::cpodes;
  double accuracy = 1e-8;
  host::Mode mode = host::Mode::continuous;
  double rate_hz = 4000;
  control::PssForm pss = control::PssForm::regularized;
  double eps = 1e-2;
  double pss_budget = 0;      ///< for every law but eq36 (0 = none)
  double law36_budget = 1.5;  ///< eq36's PSS budget [N m]
  /// "ideal" (exact measurement, no actuator limits) or "realistic" (sensors, the GAF
  /// source below, torque and speed limits scaled by torque_scale; sampled mode only).
  Tier tier = Tier::ideal;
  control::GafSource gaf = control::GafSource::encoder;
  double torque_scale = 1.0;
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
  /// Tracking laws: q_d = posture + a sin(2π f t + φ), a [rad].
  double track_amplitude = 0.05;
  double track_freq_min = 0.5, track_freq_max = 1.5;  ///< [Hz]
  double e_tol = 0.02, u_tol = 0.05;        ///< GAS bounds
  std::set<control::LawId> expect_literal;  ///< laws whose literal claim gates
  std::set<control::LawId> expect_gas;      ///< laws whose GAS gates
  long max_steps = 5'000'000;
  double max_wall_seconds = 300;
  Convergence convergence;
};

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
  std::string study;          ///< "main", "eps" or "rate"
  control::LawId law = control::LawId::eq22;
  RunConfig config;
  std::string family;
  int trial = 0;
  std::uint64_t seed = 0;
};

/// Every job of the suite, in a fixed order: main trials (law, family, trial), then the
/// convergence studies (law, ε ..., rate ..., trial).
std::vector<Job> planJobs(const Suite& suite);

}  // namespace walker::verify
