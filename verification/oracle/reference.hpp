// The verification's own measurement for the torque replay: the measurement the dense way
// (calcM, dense station Jacobians), independent of the host's O(n) operators, and the
// actuators' limits.  What a law should have commanded on it is the law's reference,
// found through the law table (LawEntry::reference: each law's file writes it from its
// equation, apart from its evaluation, with the replay kit of
// controller/laws/law_file.hpp).  The torque replay check (checks.hpp) compares it with
// the torque the walker actually received.  Slow on purpose: it runs at output samples,
// never in the control loop.
#pragma once

#include <Simbody.h>

#include <Eigen/Core>

#include <walker/controller/laws.hpp>
#include <walker/controller/measurement.hpp>
#include <walker/controller/reference.hpp>
#include <walker/system/legged_system.hpp>

namespace walker::verify {

/// Scratch of the dense measurement (sized on first use).
struct DenseScratch {
  SimTK::Matrix M, J, Jcom;
  SimTK::Vector Msz, h, v;
  SimTK::Array_<SimTK::MobilizedBodyIndex> com_bodies;
  SimTK::Array_<SimTK::Vec3> com_stations;
};

/// The measurement of docs/theory.md section 2 the dense way: the mass matrix (calcM) for
/// G = g M s_z, one station Jacobian per foot for h = Σ J_iᵀF_i and v_i = J_i u, and a CoM
/// Jacobian from the bodies' mass-centre station Jacobians for J_cᵀf_g = -Σ (J_i - J_com)ᵀF_i
/// and v_c.  Every field is filled, whatever the law reads.  q_d and q̇_d come from
/// `reference` (the posture when null).  Any legged system (the walker's: model.legged());
/// the mobilizers' indices come from the State.  The State must be realized to Velocity.
/// Rigid feet (sys.foot_constraints): the forces are the Balls' reactions, read through
/// Constraint::getConstraintForcesAsVectors (the State realized to Acceleration), at their
/// points on the feet, every foot in contact; or `foot_forces` (3 x feet, on the robot,
/// in Ground) when given: what a sampled law read.
void denseMeasurement(const host::LeggedSystem& sys, const control::Reference* reference,
                      const SimTK::State& s, control::Measurement& m, DenseScratch& scratch,
                      const Eigen::Matrix3Xd* foot_forces = nullptr);

/// Largest absolute difference of `a` from the dense `ref` over the fields a law with
/// `inputs` reads (G, h, J_cᵀf_g as declared; always q, q̇, q_d, q̇_d, v_c, u_b, f_g and
/// the per-foot data), and the largest magnitude among them (the scale of a tolerance).
struct Difference {
  double max_abs = 0;
  double scale = 0;
};
Difference measurementDifference(const control::Measurement& a, const control::Measurement& ref,
                                 const control::Inputs& inputs);

/// The actuators: |τ| ≤ limit, and torque in the direction of motion falling linearly to
/// zero at the speed limit.
Eigen::VectorXd referenceLimits(const Eigen::VectorXd& tau, const Eigen::VectorXd& qdot,
                                const Eigen::VectorXd& torque_limit,
                                const Eigen::VectorXd& speed_limit);

}  // namespace walker::verify
