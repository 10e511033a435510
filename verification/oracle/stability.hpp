// Linear stability of the closed loop at its equilibrium (docs/theory.md section 8.3): the
// Simbody System with the hosted law (continuous mode), contacts included, linearized by
// central finite differences of its state derivative, and the eigenvalues of that
// Jacobian.  A positive real part is an exponentially growing motion near the equilibrium:
// the equilibrium is not even locally stable, so the law cannot be GAS there (a necessary
// condition, not a sufficient one).
//
// Coordinates: the base's rotation about Ground's x, y and z and its translation along
// them (its generalized speeds are u_b = [ω; v] in Ground, so the velocity coordinates are
// exactly the base's u), then the joints; a locked mobilizer (the fixed base) and the
// base's rotation held by a constraint (rotation-locked mechanics) are left out.  The
// state is x = (ξ, η), positions and speeds, with ξ̇ = S η at the equilibrium (S picks the
// speeds of the coordinates that have a position: all but the flat ground's symmetries,
// the base's horizontal translation and yaw, on which nothing depends); so
//   A = [0 S; ∂u̇/∂ξ ∂u̇/∂η].
// The ledger's integrals do not feed back and are not part of x; (36)'s κ is held at 1.
#pragma once

#include <Simbody.h>

#include <Eigen/Core>

#include <complex>
#include <string>
#include <vector>

#include <walker/controller/simbody/host.hpp>

namespace walker::verify {

struct LinearizeOptions {
  bool base_rotation = true;  ///< false: the base's rotation is held (left out)
  /// The flat ground's symmetries: the base's horizontal position and its yaw change no
  /// force (the friction depends on speeds only), so they have no position coordinate
  /// (their eigenvalues would be 0, and finite differences make them ±1e-7).  Their speeds
  /// stay.  Ignored for a locked base.
  bool ground_symmetry = true;
  double step = 1e-6;         ///< central-difference step [m, rad; m/s, rad/s]
};

/// One eigenvalue and where it moves the robot.
struct LinearMode {
  std::complex<double> eigenvalue;
  double growth_rate = 0;   ///< Re λ [1/s]
  double frequency_hz = 0;  ///< |Im λ| / 2π
  /// The coordinates its eigenvector's speed part moves most, largest first, with their
  /// share of its squared norm (rad/s and m/s mixed: the base's rotations in rad/s, its
  /// translations in m/s, joints in rad/s or m/s).
  std::vector<std::pair<std::string, double>> shape;
  /// The eigenvector's position part (one entry per position coordinate), real part after
  /// normalising the largest entry to 1.
  Eigen::VectorXd direction;
};

/// Rates this small act on no trial's time scale (e^(1e-3 x 20 s) = 1.02): a mode with
/// |Re λ| below it is neutral.  The compliant feet always have some: Simbody's friction is
/// quintic-smooth at zero slip (μ = μ_s step5(v/v_t) ≈ 10 μ_s (v/v_t)³), so at rest it has
/// no linear term and the horizontal sliding of the standing robot is undamped to first
/// order (docs/simbody-notes.md).
constexpr double kNeutralRate = 1e-3;  // [1/s]

struct Linearization {
  std::vector<std::string> coordinates;  ///< "base_rx", ..., "base_tz", then joint names
  std::vector<std::string> positions;    ///< those with a position in the state
  Eigen::MatrixXd A;                     ///< (positions + coordinates) squared
  std::vector<LinearMode> modes;         ///< every eigenvalue, largest real part first
  /// The mode with the largest real part that is not neutral (the first mode when all
  /// are).
  const LinearMode& dominant() const;
  /// How many eigenvalues are neutral (|Re λ| < kNeutralRate).
  int neutralCount() const;
  /// "unstable" (some Re λ >= kNeutralRate), "stable" (every Re λ <= -kNeutralRate) or
  /// "stable up to neutral modes".
  std::string verdict() const;
};

/// Linearizes the host's closed loop about `equilibrium` (u = 0; realized to Model at
/// least).  Throws std::invalid_argument for a host in sampled mode (its law is a
/// discrete-time loop; linearize the continuous law) or with sensor models.
Linearization linearize(const host::ControllerHost& host, const SimTK::State& equilibrium,
                        const LinearizeOptions& options = {});

/// Moves `s` (at the equilibrium) along a direction of the linearization's coordinates
/// by `scale` (positions only, speeds zero): the start of an experiment that watches a
/// mode grow.
void displace(const host::ControllerHost& host, const Linearization& lin,
              const Eigen::VectorXd& direction, double scale, SimTK::State& s);

}  // namespace walker::verify
