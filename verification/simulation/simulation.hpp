// Running a hosted walker: one System (model + controller host) per Simulation, an
// integrator, and a trajectory of output samples carrying the state, the torques, the
// contact forces and the energy ledger.  One Simulation per thread.
#pragma once

#include <atomic>
#include <functional>
#include <iosfwd>
#include <limits>
#include <memory>
#include <string>
#include <stdexcept>
#include <string>
#include <vector>

#include <walker/controller/simbody/host.hpp>
#include <walker/core/enum_names.hpp>
#include <walker/model/simbody/walker_model.hpp>
#include <walker/verification/simulation/csv_schema.hpp>
#include <walker/verification/simulation/recorder.hpp>
#include <walker/verification/simulation/run_kinds.hpp>
#include <walker/verification/simulation/sample.hpp>

namespace walker::sim {


struct SimOptions {
  double duration = 2.0;          ///< [s]
  double output_interval = 0.01;  ///< output sample spacing [s]
  double accuracy = 1e-6;         ///< integrator relative accuracy
  IntegratorKind integrator = IntegratorKind::cpodes;
  double fixed_step = 2.5e-4;     ///< step of semi-explicit-euler and -euler2 [s]
  /// rk-merson-fixed: steps per control period (even, 2..1000): h = 1 / (rate · substeps).
  int substeps = 4;
  double max_wall_seconds = std::numeric_limits<double>::infinity();
  long max_steps = std::numeric_limits<long>::max();
  /// Recompute the law's torque at every output sample from its equation on a dense
  /// measurement (the torque replay of docs/theory.md section 5).
  bool replay = true;
};

/// Why a run stopped before its duration (none: it reached it).
enum class StopReason {
  none, interrupted, step_budget, wall_budget, non_finite, integrator_failed, set_up_failed
};
constexpr EnumNames<StopReason, 7> enumNames(StopReason) {
  return {"stop reason",
          {{{StopReason::none, "none"},
            {StopReason::interrupted, "interrupted"},
            {StopReason::step_budget, "step budget"},
            {StopReason::wall_budget, "wall budget"},
            {StopReason::non_finite, "non-finite state"},
            {StopReason::integrator_failed, "integrator failed"},
            {StopReason::set_up_failed, "set-up failed"}}}};
}

/// A simulation that failed: a trial that could not be set up or run (the equilibrium
/// start not found, Simbody refusing the model or the state).  A result of the trial (an
/// error row of the suite), not a programming error: verify::runJob catches this and
/// Simbody's exceptions, and nothing else.
class SimulationFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunResult {
  bool finished = false;        ///< reached the duration
  StopReason stop = StopReason::none;  ///< why not, when not finished
  std::string stop_reason;      ///< why not, in words (the stop, the step, the numbers)
  double t_end = 0;
  double wall_seconds = 0;
  long steps = 0;                ///< rk-merson-fixed: the steps of h and of 2h
  /// stepTo calls that ended at the integrator's internal step limit (kInternalStepLimit
  /// steps without reaching the next output or sample instant).  CPodes prints one
  /// "mxstep steps taken before reaching tout" message for each.
  long step_limit_returns = 0;
  double realTimeFactor() const { return wall_seconds > 0 ? t_end / wall_seconds : 0; }
};

/// Internal steps after which stepTo returns, so that the budgets are checked during a
/// long interval too.
constexpr int kInternalStepLimit = 500;

class Simulation {
 public:
  /// `mechanics`: the robot itself (compliant) or one of the referee's controls
  /// (model::Mechanics); the fixed base is locked at the initial State's pose when run.
  Simulation(const model::Morphology& morphology, host::HostOptions host_options,
             SimOptions sim_options, model::Mechanics mechanics = model::Mechanics::compliant);
  ~Simulation();

  model::WalkerModel& model() { return *model_; }
  const host::ControllerHost& host() const { return *host_; }
  const SimOptions& options() const { return opts_; }

  /// The initial State (standing, by default); change it before run().
  SimTK::State& initialState() { return initial_; }

  /// Integrates from the initial State (with the model's mechanics applied to a copy of
  /// it) to the duration, calling `on_sample` at t = 0 and every output interval.  Never throws for integrator failures, non-finite
  /// states or exceeded budgets: those end the run with a stop reason.
  RunResult run(const std::function<void(const Sample&)>& on_sample);

  /// Set from another thread to stop a run (it ends with stop reason "interrupted").
  void setCancel(const std::atomic<bool>* cancel) { cancel_ = cancel; }

  /// The sample at a State (realized to Acceleration inside), by the Recorder.
  Sample sampleAt(const SimTK::State& s) const { return recorder_->record(s); }

 private:
  std::unique_ptr<model::WalkerModel> model_;
  std::unique_ptr<host::ControllerHost> host_;
  std::unique_ptr<Recorder> recorder_;  // with the replay's scratch (one per thread)
  SimOptions opts_;
  SimTK::State initial_;
  const std::atomic<bool>* cancel_ = nullptr;
};

/// Integrates any hosted legged system (the host's, e.g. one built by hand) from `initial`
/// (topology realized; the host initializes a copy) to the duration, as Simulation::run
/// does the walker's: `on_sample` gets a Recorder's sample at the start and every output
/// interval (in sampled mode recorded after the control sample taken at that instant, when
/// the output interval is a whole number of control periods).  Throws
/// std::invalid_argument for bad options; never for integrator failures, non-finite
/// states, exceeded budgets or `cancel` (those end the run with a stop reason).
RunResult runHosted(const host::ControllerHost& host, const SimTK::State& initial,
                    const SimOptions& options, const std::function<void(const Sample&)>& on_sample,
                    const std::atomic<bool>* cancel = nullptr);

/// The bodies whose poses a Sample carries (CSV columns pose_<name>_*): "trunk_middle"
/// (the base), then the body each joint moves, in the paper's joint order:
/// "<leg>_coxa", "<leg>_femur", "<leg>_tibia" per leg, "trunk_<child>" per trunk joint.
std::vector<std::string> bodyNames(const model::Morphology& m);

/// Writes samples as CSV (the columns of verification/simulation/csv_schema.hpp, documented in
/// README.md): every number as the shortest
/// decimal that reads back as the same double (std::to_chars; at most 17 significant
/// digits), so that a reader (apps::readCsv, strtod) gets the recorded values bit for bit.
/// One stream write per row and no flush: the stream's state says whether a write failed.
class CsvWriter {
 public:
  /// The columns for the model's joints, feet and bodies and for the outputs of `law`, the
  /// run's law (its LawEntry::outputs).  Throws std::invalid_argument for a law output
  /// named like another column (csv::fileColumns).
  CsvWriter(std::ostream& out, const model::WalkerModel& model, control::LawId law);
  /// Writes one row (the first with the header line before it); energy_residual is
  /// relative to the first row written.
  void write(const Sample& s);

 private:
  std::ostream& out_;
  std::string header_;       ///< until the first row is written
  std::vector<csv::FileColumn> columns_;
  std::vector<double> first_;  ///< the first row's values (of the from_first_row columns)
  std::vector<char> row_;    ///< the row being formatted (reused)
  bool started_ = false;
};

}  // namespace walker::sim
