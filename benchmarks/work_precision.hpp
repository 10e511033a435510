// walker-bench --work-precision: wall time against trajectory error, for each integrator
// and setting, on the runs `walker simulate` makes (benchmarks/README.md, "Work-precision"),
// and, in walker-mujoco-bench, MuJoCo's on the same robot and law in the same rounds.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <walker/controller/laws.hpp>
#include <walker/controller/simbody/host.hpp>
#include <walker/model/morphology.hpp>

namespace walker::bench {

/// One case of the study: a law, a mode (sampled at 1 kHz or continuous), a duration, and
/// the output interval at whose instants the error is measured.
struct WpCase {
  std::string name;
  control::LawId law;
  host::Mode mode;
  double duration;
  double interval;
  std::uint64_t seed = 1;  ///< the start perturbation's (bench::perturbStance), --seed
};

/// The fixed steps [s] every fixed-step integrator of the study is run at, the project's
/// and the other simulator's alike: whole fractions of the 1 ms control period (the torque
/// is held over it), 1 ms to 1/40 ms, so that neither simulator's cheapest setting is an
/// artefact of a coarser grid than the other's.
const std::vector<double>& fixedSteps();

/// An integrator and its setting: an accuracy (error-controlled), a number of steps per
/// control period (rk-merson-fixed) or a fixed step [s] (another simulator's).
struct WpSetting {
  std::string integrator;  ///< sim::toString(kind), or another simulator's name
  double accuracy = 1e-6;
  int substeps = 4;
  double step = 0;
  std::string label() const;
};

/// A run's trajectory at the output instants and its cost.
struct WpOutcome {
  bool finished = false;
  std::string stop;
  double wall = 0;
  double cpu = 0;  ///< the process's CPU time over the run [s] (the machine is shared)
  long steps = 0;
  double physics = -1;  ///< max_t |E(t) - E(0)| [J]; negative: not measured
  std::vector<double> t;
  std::vector<std::array<double, 3>> p;  ///< trunk (base body) origin in Ground [m]
  std::vector<std::vector<double>> q;    ///< joint angles, the robot's order [rad]
};

/// Another simulator run in the same rounds (walker-mujoco-bench): its settings for a case
/// (empty: it does not run the case), its finest setting and the one whose distance from
/// the finest is the floor of its errors, and a run.
struct WpSimulator {
  std::string name;
  std::vector<WpSetting> (*settings)(const WpCase&);
  WpSetting (*finest)(const WpCase&, bool floor);
  WpOutcome (*run)(const model::Morphology&, const WpCase&, const WpSetting&, double max_wall);
};

/// The start of every case, walker-bench's perturbed stance (bench::perturbStance: ±0.02
/// rad, ±0.2 rad/s, the case's seed; not walker simulate's generator): joint angles
/// and rates (the robot's order) and the base's pose and velocity ([ω; v] in Ground).
struct WpStart {
  std::vector<double> q, u;
  std::array<double, 3> p;     ///< base origin in Ground [m]
  std::array<double, 4> quat;  ///< base orientation (w, x, y, z)
  std::array<double, 6> base_u;
};
WpStart wpStart(const model::Morphology& m, const WpCase& c);

/// The process's CPU time [s] (CLOCK_PROCESS_CPUTIME_ID; every run is single-threaded).
double cpuSeconds();

/// The law's parameters as `walker simulate` sets them for the case (default gains).
control::LawParams wpLawParams(const model::Morphology& m, const WpCase& c);

/// Runs the work-precision study with walker-bench's arguments after --work-precision
/// (see the usage text it prints for --help); `extra` also runs in every round.  Returns
/// the exit status: 0, 2 on bad arguments (naming the argument and its value).
int workPrecisionMain(int argc, char** argv, const WpSimulator* extra = nullptr);

}  // namespace walker::bench
