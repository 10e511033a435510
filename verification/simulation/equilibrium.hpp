// The closed loop's static equilibrium: the pose at which a hosted legged robot, at rest
// (u = 0), feels no net generalized force: the law's joint torques, gravity and the contact
// forces balance in every free coordinate.  This is where a law really stands: every foot
// pressed in by its static load, and, for a law that does not carry the contact loads in
// its joints ((2), (12), (22), (25)), the sag of its joint springs under them.  The referee
// starts (docs/theory.md section 8.1) begin here so that what a trial measures is the claim,
// not the transient of a robot tipping onto its feet.
//
// At rest the Stribeck friction of the compliant contacts is zero and the normal forces
// and gravity are vertical, so horizontal translation and yaw are neutral: they are not
// solved for (any value is an equilibrium) and the equilibrium is found over the base's
// roll and pitch (about Ground's x and y), its height and the joints, by Newton's method
// on the generalized-force residual with a finite-difference Jacobian, backtracking and
// Levenberg damping; where that fails (soft joints on stiff feet make it badly scaled), by
// Newton's method over the joints alone with the base re-seated on its feet inside every
// evaluation.  A locked mobilizer (the fixed base) and a held coordinate (the base's rotation
// under a constraint, the joints when re-seating the base after a joint offset) are left
// as they are, with their rows.
#pragma once

#include <Simbody.h>

#include <string>

#include <walker/controller/simbody/host.hpp>
#include <walker/verification/simulation/run_spec.hpp>

namespace walker::verify {

struct EquilibriumOptions {
  bool base_rotation = true;  ///< solve for the base's roll and pitch
  bool base_height = true;    ///< solve for the base's height
  bool joints = true;         ///< solve for the joint angles (false: re-seat the base only)
  /// Converged when every residual generalized force is below this fraction of m g [N,
  /// N m per m of lever; the residual rows mix forces and moments about Ground's axes].
  double tolerance = 1e-10;
  int max_iterations = 60;
  double step = 1e-7;         ///< finite-difference step of the Jacobian [m, rad]
};

struct EquilibriumResult {
  bool converged = false;
  int iterations = 0;
  double residual = 0;       ///< max |generalized force| over the solved rows at the end
  int feet_loaded = 0;       ///< feet with a positive normal force there
  double min_foot_load = 0;  ///< the smallest of the feet's normal forces [N]
  std::string message;       ///< why it did not converge ("" when it did)
  /// equilibriumStart: the fraction of the joint offsets applied (1, or less where the
  /// whole offsets would have lifted a foot)
  double offset_scale = 1;
};

/// Moves `s` (topology realized, any time) to the host's closed-loop equilibrium nearest
/// to its pose, with u = 0.  The host's law is evaluated at the State's time (q_d, q̇_d from
/// its reference) by host.initialize (which also resets its ledger and κ; do it again
/// before a run).  Use a continuous-mode host without sensor models: at rest the PSS
/// injects nothing, so the sampled law's equilibrium is the same, and quantised encoders
/// would make the residual piecewise constant.  Throws std::invalid_argument for an empty
/// set of coordinates; never for a solve that fails (converged false, with the message).
EquilibriumResult solveEquilibrium(const host::ControllerHost& host, SimTK::State& s,
                                   const EquilibriumOptions& options = {});

/// What an equilibrium is solved with: `spec` in continuous mode, the ideal tier (no sensor
/// models) with the actuator limits it had (scaled as in its tier), the regularized PSS (at
/// rest no PSS form injects anything) and the default integrator.
RunSpec equilibriumSpec(const RunSpec& spec);
RunSetup equilibriumSetup(const RunSpec& spec, int joint_count);

/// The start of a run in its law's equilibrium: the run `spec` (law, gains, reference at
/// t = 0, actuator limits, mechanics) solved from the standing pose on a continuous host
/// without sensors of its own, then each joint offset by `joint_offsets` (empty: none; the
/// joint numbering) and the base re-seated on its feet (its roll, pitch and height solved
/// again with the joints held); offsets that would lift a foot are halved until every foot
/// stays loaded (at most five times; EquilibriumResult::offset_scale).  Writes the pose into `s`, a State of a model built from
/// `morph` with the same mechanics, with u = 0.  Under rotation-locked mechanics the base's
/// rotation is held (the constraint's).
EquilibriumResult equilibriumStart(const model::Morphology& morph, const RunSpec& spec,
                                   const std::vector<double>& joint_offsets, SimTK::State& s,
                                   const EquilibriumOptions& options = {});

/// Rigid feet (model::Mechanics::rigid_feet; equilibriumStart comes here): the law's rest
/// on its held feet, written into `s` (a State of a model of `morph` with rigid feet) with
/// u = 0.  For a law that feeds contact forces back, the set point (the standing State);
/// for the others, by Newton's method on the constraint manifold (moves in the null space
/// of the Balls' velocity Jacobian, projected back by System::projectQ).  `residual`:
/// max |M u̇| there [N, N m]; converged below options.tolerance m g.
EquilibriumResult rigidFeetEquilibrium(const model::Morphology& morph, const RunSpec& spec,
                                       SimTK::State& s, const EquilibriumOptions& options = {});

}  // namespace walker::verify
