// Sphere-ground contact in closed form: spheres on a robot's bodies against the flat ground
// z = h, with the compliant contact model of Simbody 3.7's CompliantContactSubsystem for a
// sphere on a half-space (Hertz stiffness, Hunt-Crossley dissipation, Stribeck friction),
// computed without a contact tracker.  The ground is a plane, so there is nothing to track:
// Simbody's tracker sweeps every surface on every evaluation (its broad phase pairs the
// half-space with every sphere, touching or not), which cost the walker 21 % of an
// evaluation with its whole-body contact spheres (benchmarks/README.md, "Per-evaluation
// cost").  tests/test_ground_contact.cpp holds it to Simbody's own on random states.
//
// The model, per sphere of radius r and centre C (docs/theory.md section 2):
//   depth d = r - (C_z - h); a contact while d > 0 (counted even when its force is zero);
//   contact point P = C - (r - d/2) ẑ, halfway between the undeformed surfaces;
//   f_H = (4/3) κ d sqrt(r κ d) = (4/3) k sqrt(r) d^(3/2), κ = k^(2/3), k the pair's
//   effective stiffness (Simbody's two surfaces' k^(2/3) in series: each surface 2^(3/2) k);
//   v = v_C + ω × (P - C), the sphere's material velocity at P; ḋ = -v_z; v_t = (v_x, v_y);
//   f_N = f_H (1 + 1.5 c ḋ); when f_N <= 0 the whole force, its potential and its loss are 0;
//   friction μ(|v_t|) = Stribeck(μ_s, μ_d; v_trans) + μ_v |v_t|, F_f = -f_N μ v_t / |v_t|
//   (none below |v_t| = SimTK::SignificantReal);
//   F = f_N ẑ + F_f on the sphere's body at P (no moment about P);
//   PE = (2/5) f_H d;  loss = 1.5 c f_H ḋ² + f_N μ |v_t|, integrated in the State.
// Plain Simbody, no Eigen.
#pragma once

#include <Simbody.h>

#include <vector>

namespace walker::host {

/// The contact of the robot's surfaces with the ground: the pair's effective parameters
/// (what CompliantContactSubsystem makes of two surfaces' ContactMaterials), SI units.
struct ContactModel {
  double stiffness = 0;        ///< k [Pa]: the pair's effective Hertz stiffness E*
  double dissipation = 0;      ///< c [s/m]: Hunt-Crossley
  double static_friction = 0, dynamic_friction = 0, viscous_friction = 0;  ///< μ_s, μ_d [1], μ_v [s/m]
  double transition_velocity = 0;  ///< v_trans [m/s]: the Stribeck curve's scale
};

/// A sphere on a body: its body, its centre in the body frame, its radius.
struct GroundSphere {
  SimTK::MobilizedBodyIndex body;
  SimTK::Vec3 centre_B;
  double radius = 0;
};

/// One sphere's contact with the ground in a State.
struct SphereContact {
  int sphere = 0;                  ///< index into GroundContact::spheres()
  SimTK::MobilizedBodyIndex body;  ///< the sphere's body
  SimTK::Vec3 point;               ///< P, in Ground [m]
  SimTK::Vec3 force;               ///< the ground's force on the body at P, in Ground [N]
  double depth = 0;                ///< d [m]
  double potential_energy = 0;     ///< (2/5) f_H d [J]
  double power_dissipated = 0;     ///< [W], >= 0
};

/// The contacts of every sphere as a Simbody Force: add it with
/// `SimTK::Force::Custom(forces, contact)` (the Force owns it; keep the pointer to read
/// it).  It allocates one z, the energy its contacts have dissipated, and computes the
/// contacts once per State (a lazy cache entry of Stage::Velocity), for its own calcForce
/// and for every reader (the host, the recorder, the oracle).
class GroundContact : public SimTK::Force::Custom::Implementation {
 public:
  GroundContact(const SimTK::GeneralForceSubsystem& forces, const ContactModel& model,
                double ground_height, std::vector<GroundSphere> spheres);

  const ContactModel& model() const { return model_; }
  double groundHeight() const { return height_; }
  const std::vector<GroundSphere>& spheres() const { return spheres_; }

  /// The spheres touching the ground in `s` (realized to Velocity).
  const std::vector<SphereContact>& contacts(const SimTK::State& s) const;
  /// Σ (2/5) f_H d over the contacts; a State realized to Position only is read at rest
  /// (every touching sphere's f_H > 0), as Simbody's contact subsystem does.
  double potentialEnergy(const SimTK::State& s) const;
  /// The energy the contacts have dissipated since the start: the z it integrates [J].
  double dissipatedEnergy(const SimTK::State& s) const;

  // SimTK::Force::Custom::Implementation
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces,
                 SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override;
  void realizeTopology(SimTK::State& s) const override;
  void realizeAcceleration(const SimTK::State& s) const override;
  bool dependsOnlyOnPositions() const override { return false; }

 private:
  void compute(const SimTK::State& s, bool at_rest, std::vector<SphereContact>& out) const;

  const SimTK::GeneralForceSubsystem& forces_;
  SimTK::SubsystemIndex sub_;
  ContactModel model_;
  double kappa_ = 0;  ///< k^(2/3), once
  double height_ = 0;
  std::vector<GroundSphere> spheres_;  ///< sorted by body
  // State indices, written once in realizeTopology.
  mutable SimTK::ZIndex z_;
  mutable SimTK::CacheEntryIndex cache_;
  mutable std::vector<const SimTK::MobilizedBody*> mobods_;  ///< each sphere's body's handle
};

}  // namespace walker::host
