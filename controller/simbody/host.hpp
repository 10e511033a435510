// The Simbody host of a control law: a Force::Custom that fills the Measurement from
// the State (docs/theory.md section 2), calls the pure law, applies the joint torques and
// integrates the energy ledger (docs/theory.md section 5) in the State.
//
// Measurement, exactly and with O(n) operators (no calcM, no dense Jacobian):
//  - G = g M s_z with one multiplyByM;
//  - h = Σ J_iᵀ F_i with one multiplyBySystemJacobianTranspose of the contact forces
//    applied at the contact points;
//  - J_cᵀ f_g = -Σ J_ciᵀ F_i, J_ci = ∂(p_i - p_c)/∂q_j at fixed base: one more
//    Jacobian-transpose product of the contact forces at the contact points minus the
//    total force distributed over the bodies' mass centres by mass (that is J_comᵀ ΣF);
//  - m, v_c from Simbody; contact forces from the System's ground contact and its
//    CompliantContactSubsystem (host::forEachGroundContact, system/legged_system.hpp).
//
// Modes (docs/theory.md section 5):
//  - continuous: the law's torque is applied at every integrator stage;
//  - sampled: the torque is evaluated at the sample instants t_k = k / rate and held
//    (zero-order hold) in a discrete State variable updated by a periodic event
//    handler.  The ledger still evaluates τ_rest and σ at every stage, so Π carries
//    the whole cost of holding.
//
// The System is any Simbody legged system, given by its description (legged_system.hpp):
// the walker built from a model file is one (model::WalkerModel::legged()), a robot built
// by hand another.  The law is a built-in one or one registered through the law table
// (controller/law_table.hpp), named by HostOptions::law.id.
//
// Everything that changes lives in the State: the ledger integrals and κ (law 36) are
// z variables, the held torque a discrete variable (invalidating Dynamics), the
// measurement and evaluation a lazily realized cache entry (depending on Velocity).  One
// System serves many States; the only mutable members are the State indices, written in
// realizeTopology, and the mobilizers' q and u indices, resolved in realizeModel.
#pragma once

#include <Simbody.h>

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>

#include <walker/controller/law_table.hpp>
#include <walker/controller/laws.hpp>
#include <walker/controller/measurement.hpp>
#include <walker/controller/reference.hpp>
#include <walker/controller/sensors.hpp>
#include <walker/core/ledger.hpp>
#include <walker/core/mode.hpp>
#include <walker/system/legged_system.hpp>

namespace walker::host {

struct HostOptions {
  /// The law (law.id: a built-in law, or one registered with control::registerLaw) and its
  /// gains, PSS and (36)'s parameters.
  control::LawParams law;
  std::shared_ptr<const control::Reference> reference;  ///< null: the posture
  Mode mode = Mode::continuous;
  double rate_hz = 4000;          ///< sampled mode's control rate [Hz]
  /// Actuator limits: |τ| ≤ torque limit, and the DC-motor torque-speed line: torque in
  /// the direction of motion falls linearly to zero at the joint's speed limit.
  bool torque_limits = false;
  double torque_scale = 1.0;      ///< multiplies every joint's torque limit
  /// Realistic tier (sampled mode only): the law sees the measurement through the sensor
  /// and estimator models of controller/sensors.hpp, evaluated at each sample, with
  /// their filter state in the Simbody State.
  bool sensing = false;
  control::SensorParams sensors;
  /// Measure every field, not only those the law reads (control::Inputs): for tests and
  /// benchmarks that compare the whole measurement.
  bool measure_everything = false;
  /// The joints' mechanical stops at their angle limits: beyond a limit by x (q past it,
  /// moving further in at ẋ) a joint feels the restoring torque k x (1 + d ẋ), never pulling
  /// (a Hunt-Crossley stop), applied by the host and booked in the ledger as W_stop.  k and
  /// d are the joint's (ActuatedJoint::stop_stiffness and stop_dissipation: a model file's
  /// joint "stop", else core/constants.hpp's defaults, 100 per radian times the joint's
  /// torque limit and 1 s/rad).  Joints without limits (continuous) have none.  They are
  /// the robot's: they do not enter the law's torque, its replay or Π.
  bool joint_stops = true;
  /// Seams for tests only (not reachable from the command line), to show that the
  /// checks catch a wrong controller:
  ///  - evaluate_override evaluates a variant of the law instead of control::evaluate;
  ///  - hold_override changes the torque about to be held at a sample (sampled mode),
  ///    e.g. a host that never writes it.
  std::function<void(const control::LawParams&, const control::Measurement&,
                     const control::LawState&, control::Evaluation&)>
      evaluate_override;
  std::function<void(Eigen::VectorXd& tau)> hold_override;
};

/// Whether a law feeds the measured contact forces back into its torque (h in (8), (10),
/// (15); J_cᵀf_g and v_c·f_g in (27), (36); v_c·f_g in (25)'s σ; a registered law, which
/// may read any field, counts as one), and how: "" for the laws that read none.  On rigid
/// feet these run in sampled mode only (docs/theory.md section 8.6).
const char* contactFeedback(control::LawId id);
bool feedsContactForces(control::LawId id);

class ControllerHost {
 public:
  /// Adds the host Force to the system's force subsystem (and, in sampled mode, the
  /// sampling event handler to its System); realize the topology after this (a System
  /// whose topology is realized, e.g. a finalized WalkerModel's, throws std::logic_error).
  /// Throws std::invalid_argument for a description that validate() refuses and for impossible
  /// options (sizes, an unknown law, a dead-band PSS in continuous mode, a non-positive
  /// rate).  At realizeModel, throws std::invalid_argument for an actuated mobilizer that
  /// has not exactly one q and one u.
  /// The walker built from a model file: ControllerHost(model.legged(), options), before
  /// model.finalize().
  ControllerHost(const LeggedSystem& system, HostOptions options);
  ~ControllerHost();
  ControllerHost(const ControllerHost&) = delete;
  ControllerHost& operator=(const ControllerHost&) = delete;

  const HostOptions& options() const;
  /// The description the host reads (its own copy).
  const LeggedSystem& system() const;
  /// The law's description (from the law table).
  const control::LawInfo& law() const;

  /// Resets the ledger to zero, κ to 1 and (sampled) the held torque to the law's value
  /// at the State's time.  Call on the initial State (topology realized).
  void initialize(SimTK::State& s) const;

  /// The measurement, the law's evaluation, and the applied torque at the State
  /// (realized to Velocity at least; computed lazily and cached in the State).
  const control::Measurement& measurement(const SimTK::State& s) const;
  const control::Evaluation& evaluation(const SimTK::State& s) const;
  /// The torque the joints receive: the law's (continuous) or the held one (sampled),
  /// after the actuator limits when they are on.
  Eigen::VectorXd appliedTorque(const SimTK::State& s) const;
  /// Before the actuator limits: the law's torque now (continuous) or the held one.
  Eigen::VectorXd lawTorque(const SimTK::State& s) const;
  /// Sampled mode: the time of the sample whose torque is held (NaN in continuous mode).
  double heldSampleTime(const SimTK::State& s) const;
  Powers powers(const SimTK::State& s) const;
  Ledger ledger(const SimTK::State& s) const;
  /// The ledger's integrands at the State: what the host integrates there [W].
  Ledger ledgerRates(const SimTK::State& s) const;
  double kappa(const SimTK::State& s) const;
  /// Whole-body contact: the ground's vertical force on body b [N] (zero on a foot's body,
  /// whose contact is the measurement's; zero on rigid feet, which have no ground).
  double bodyGroundForce(const SimTK::State& s, SimTK::MobilizedBodyIndex b) const;

  /// Fills a measurement exactly from a State realized to Velocity (q_d, q̇_d from the
  /// reference).  Also used by tests and benchmarks.
  void fillMeasurement(const SimTK::State& s, control::Measurement& m) const;

  /// What the law saw at the last sample (realistic tier: sensed; else exact).
  const control::Measurement& sampledMeasurement(const SimTK::State& s) const;

  /// Sampled mode: evaluates the law now and stores the torque to hold; does nothing if
  /// the held torque is already this instant's.  The host's event handler calls it at
  /// every t_k = k / rate; a driver that steps to t_k itself may call it first (then
  /// reinitialize its integrator at Stage::Dynamics), e.g. to record the state after the
  /// sample.
  void sample(SimTK::State& s) const;

  class Impl;

 private:
  Impl* impl_;  // owned by the Force::Custom in the System
};

}  // namespace walker::host
