// `walker simulate`: one run from the command line's options (SimulateArgs), its summary
// printed, its CSV, morphology file, figures and animation written, and its exit status
// (0: the run finished and its own checks held).  The command line (apps/cli_simulate.cpp)
// only fills SimulateArgs.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <walker/apps/plot.hpp>
#include <walker/model/morphology.hpp>
#include <walker/verification/simulation/run_reference.hpp>
#include <walker/verification/simulation/run_spec.hpp>

namespace walker::apps {

struct SimulateArgs {
  std::string morphology = "arachnid";
  std::string law = "pd";
  /// Tier, mode, rate, PSS, GAF, sensors, integrator, accuracy, duration, output interval
  /// and torque limits, as the options set them; the law, gains and reference are filled
  /// from the rest by runSimulate.
  verify::RunSpec run;
  std::string out;
  std::uint64_t seed = 0;
  double perturb = 0;
  double drop = 0;
  verify::Start start = verify::Start::standing;
  std::string controller;
  verify::ReferenceSpec reference;  // the gait, its parameters, the reconfiguration's blend
  std::string reconfigure;          // FROM:TO@Ts (model::parseReconfiguration)
  std::string plot_dir;
  std::string animate;          // --animate FILE: the run's HTML animation
  bool quiet = false;           // no progress line
  bool fast = false;            // --fast: verify::kFast was applied
  SimulateArgs() { run.max_wall_seconds = 3600; }  // --max-wall's default: an hour
};

/// The right legs of a general robot for the figures (`walker plot`): the feet whose centres
/// lie right of the floating base (y < 0 in its frame, standing), rear to front, each with
/// the three joints nearest it.  Empty for the walker (the plot knows its legs).
std::vector<PlotLeg> plotLegs(const model::Morphology& m);

/// Runs `walker simulate`, printing to `out`; returns the exit status (1 when the run
/// stopped early or its gating checks failed).  Throws std::invalid_argument for bad
/// arguments.
int runSimulate(const SimulateArgs& a, std::ostream& out);

/// walker simulate --initial ROW: the start walker falsify found, replayed (its trajectory
/// to `csv` unless empty); 1 unless the row's robustness is reproduced.
int replayRow(const std::string& row_file, const std::string& csv, std::ostream& out);

}  // namespace walker::apps
