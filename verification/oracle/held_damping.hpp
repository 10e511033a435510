// How far one control period of a held joint damper moves the joint rates: the bound that
// fits a robot's default K_D to a sampled control loop (docs/theory.md section 4.4).
//
// A sampled law holds τ = -K_D q̇_k over the period T.  Over one period, with the other
// forces left out, u_{k+1} = u_k - T M⁻¹ Sᵀ K_D S u_k, so the joint rates are multiplied by
// I - T A K_D, A = S M⁻¹ Sᵀ the joints' block of the inverse mass matrix (floating base
// free, every other joint free).  Its eigenvalues are 1 - T λ_i, λ_i those of A K_D
// (real and positive: A K_D is similar to K_D^½ A K_D^½).  The held damper overshoots past
// T λ_max = 1 and is unstable past 2, whatever each joint's inertia with the others held:
// A's diagonal exceeds the inverse of that inertia when a neighbouring joint or the base
// gives way (a hip pitch whose knee and trunk move with it).
#pragma once

#include <Eigen/Core>

namespace walker::model {
struct Morphology;
}

namespace walker::verify {

/// T λ_max(A K_D) of `m` at its posture (level base, no contact), for the joint dampings
/// `K_D` (one per joint, > 0) held over `period` seconds.  Throws std::invalid_argument for
/// a K_D of the wrong size or a non-positive period.
double heldDampingRadius(const model::Morphology& m, const Eigen::VectorXd& K_D, double period,
                         bool feet_pinned = false);

}  // namespace walker::verify
