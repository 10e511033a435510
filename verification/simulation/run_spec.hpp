// One run's specification: the law, tier, mode, rate, PSS, GAF, integrator, accuracy and
// actuator limits of a run, whether `walker simulate` or a suite's job asked for it, and
// the one place they become the host's options and the integrator's (runSetup).  The
// command line and the suite runner fill a RunSpec each; neither builds HostOptions.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>

#include <walker/controller/laws.hpp>
#include <walker/controller/pss.hpp>
#include <walker/controller/reference.hpp>
#include <walker/controller/sensors.hpp>
#include <walker/controller/simbody/host.hpp>
#include <walker/core/enum_names.hpp>
#include <walker/verification/simulation/run_kinds.hpp>
#include <walker/verification/simulation/simulation.hpp>

namespace walker::verify {

/// Where a run starts (docs/theory.md section 8.1): `touching`, the lowest foot just touching
/// the ground (no foot loaded: the robot tips and sinks onto its feet); `standing`, every
/// foot pressed in by the static Hertz penetration of m g shared equally, at the posture;
/// `equilibrium`, the law's own static equilibrium (verification/simulation/equilibrium.hpp).
enum class Start { touching, standing, equilibrium };
constexpr EnumNames<Start, 3> enumNames(Start) {
  return {"start",
          {{{Start::touching, "touching"},
            {Start::standing, "standing"},
            {Start::equilibrium, "equilibrium"}}}};
}
inline const char* toString(Start s) { return enumToString(s); }

struct RunSpec {
  control::LawId law = control::LawId::pd;
  /// The robot itself, or one of the referee's controls (model/simbody/walker_model.hpp).
  model::Mechanics mechanics = model::Mechanics::compliant;
  /// Empty: control::Gains::defaults for the robot's joints.
  std::optional<control::Gains> gains;
  control::Law36Params law36;
  /// The desired trajectory; null: the posture.
  std::shared_ptr<const control::Reference> reference;
  Tier tier = Tier::ideal;
  host::Mode mode = host::Mode::continuous;  ///< the realistic tier is always sampled
  double rate_hz = 4000;                     ///< sampled mode's control rate [Hz]
  control::PssForm pss = control::PssForm::regularized;
  double eps = 1e-2;      ///< PSS threshold [rad/s]
  double pss_budget = 0;  ///< per-joint PSS torque budget [N m], 0: none
  /// Ideal tier: clamp the torques to the joints' limits (the realistic tier always does).
  bool torque_limits = false;
  /// Realistic tier: the sensor models, the GAF source (which replaces sensors.gaf) and
  /// the factor on every joint's torque limit.
  control::SensorParams sensors;
  control::GafSource gaf = control::GafSource::encoder;
  double torque_scale = 1.0;
  /// Empty: CPodes in continuous mode, RK-Merson in sampled mode (measured,
  /// benchmarks/README.md: CPodes finishes continuous PSS runs where RK-Merson stalls; in
  /// sampled mode every sample restarts CPodes and RK-Merson is 3-4x faster).
  std::optional<sim::IntegratorKind> integrator;
  double accuracy = 1e-6;
  int substeps = 4;  ///< rk-merson-fixed: steps per control period
  /// semi-explicit-euler and semi-explicit-euler2: the fixed step [s]
  double fixed_step = 2.5e-4;
  double duration = 2.0;          ///< [s]
  double output_interval = 0.01;  ///< [s]
  long max_steps = std::numeric_limits<long>::max();
  double max_wall_seconds = std::numeric_limits<double>::infinity();
};

/// What a run is built from.
struct RunSetup {
  host::HostOptions host;
  sim::SimOptions sim;
  model::Mechanics mechanics = model::Mechanics::compliant;
};

/// The mode the run has: sampled in the realistic tier, the spec's otherwise.
host::Mode effectiveMode(const RunSpec& spec);
/// The period of the control loop: 1/rate_hz in sampled mode, 0 in continuous mode [s].
double controlPeriod(const RunSpec& spec);
/// The integrator the run uses: the spec's, or the default of its effective mode.
sim::IntegratorKind effectiveIntegrator(const RunSpec& spec);
/// The host's and the integrator's options of a run on a robot with `joint_count` joints.
RunSetup runSetup(const RunSpec& spec, int joint_count);

/// `walker simulate --fast`: the cheapest integrator and setting that keep the trunk within
/// 1e-3 m of the finest run over 1 s of pd and eq22 stance sampled at 1 kHz
/// (benchmarks/README.md, "Work-precision"), for gait and gain iteration.  Its energy
/// checks report and do not gate (an accuracy above the gating range).
struct FastPreset {
  sim::IntegratorKind integrator;
  double accuracy;  ///< the printed energy checks' tolerance (10 · accuracy · 1 J): not gated
  int substeps;
  double rate_hz;
  double fixed_step;  ///< [s]
};
/// First-order Euler at a fixed 1/3 ms, three steps per sample: the cheapest setting of the
/// study to reach 1e-3 m on both laws from each of three starts (0.5 ms misses on one).
inline constexpr FastPreset kFast{sim::IntegratorKind::semi_explicit_euler, 1e-2, 4, 1000, 1e-3 / 3};
/// `spec` in sampled mode with the preset's rate, integrator, accuracy, substeps and step.
void applyFast(RunSpec& spec);
/// "sampled at 1000 Hz, rk-merson at accuracy 1e-02": the preset, for help and summaries.
std::string fastText();

}  // namespace walker::verify
