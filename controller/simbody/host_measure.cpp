// The host's measurement (docs/theory.md section 2) and contact terms (host_impl.hpp).
#include <walker/controller/simbody/host_impl.hpp>

namespace walker::host {

// Each Ball's reaction on its foot, at its point on the foot, in Ground (the matter
// subsystem realized to Acceleration).  getBallReactionForceOnBody2 returns the
// multipliers, which are the constraint force on the left-hand side of M u̇ = f - Gᵀλ:
// the force applied is minus that (measured: a standing robot's feet get -m g/4 from it).
void ControllerHost::Impl::reactions(const State& s, Eigen::Matrix3Xd& F) const {
  for (int i = 0; i < nf_; ++i) {
    const Vec3 f = -(foot_mobods_[i]->getBodyRotation(s) *
                     ball(i).getBallReactionForceOnBody2(s));
    F.col(i) = Eigen::Vector3d(f[0], f[1], f[2]);
  }
}

// The law's evaluation and the contact powers of the measurement in `c`.
void ControllerHost::Impl::evaluate(const State& s, HostCache& c) const {
  control::LawState ls;
  ls.kappa = s.getZ(sub_)[z0_ + kKappa];
  evaluateLaw(c.m, ls, c.eval);
  // Contact powers: P_c = Σ F_i·v_i, P_rel = Σ F_i·(v_i - v_c), P_rot = ω_b·Σ r_i × F_i.
  const control::Measurement& m = c.m;
  Powers& p = c.contact_powers;
  p.P_rel = 0;
  Vec3 moment(0);
  Eigen::Vector3d F_total = Eigen::Vector3d::Zero();
  for (int i = 0; i < m.footCount(); ++i) {
    const Eigen::Vector3d F = m.foot_force.col(i);
    p.P_rel += F.dot(m.foot_v_rel.col(i));
    F_total += F;
    const Eigen::Vector3d r = m.foot_p_rel.col(i);
    const Eigen::Vector3d rxF = r.cross(F);
    moment += Vec3(rxF.x(), rxF.y(), rxF.z());
  }
  p.P_c = p.P_rel + F_total.dot(m.v_c);
  p.P_rot = m.u_b[0] * moment[0] + m.u_b[1] * moment[1] + m.u_b[2] * moment[2];
}

// The measurement of docs/theory.md section 2, exactly, with O(n) operators.  Rigid
// feet: the contact forces `rigid` (per foot, on the robot, in Ground) at the Balls'
// points, every foot in contact; compliant feet (rigid null): the contact subsystem's.
// `ground` (optional): the ground's contact on the other bodies, from the same loop.
void ControllerHost::Impl::fillInto(const State& s, control::Measurement& m,
                                    SimTK::Vector_<SpatialVec>& F_bodies, SimTK::Vector& gen,
                                    SimTK::Vector& Ms, const Eigen::Matrix3Xd* rigid,
                                    BodyGround* ground) const {
  const SimTK::SimbodyMatterSubsystem& matter = sys_.matter();
  const int n = n_;
  const SimTK::Vector& u = s.getU();
  m.t = s.getTime();
  for (int k = 0; k < n; ++k) {
    m.q[k] = s.getQ()[q_[k]];
    m.qdot[k] = u[u_[k]];
  }
  if (opts_.reference)
    opts_.reference->evaluate(m.t, m.q_des, m.qdot_des);
  else
    for (int k = 0; k < n; ++k) m.q_des[k] = sys_.posture[k], m.qdot_des[k] = 0;
  m.mass = mass_;
  m.g = sys_.gravity;
  Vec3 p_c, v_c;
  massCentre(s, p_c, v_c);
  m.v_c = Eigen::Vector3d(v_c[0], v_c[1], v_c[2]);
  const int b0 = base_u_;
  for (int i = 0; i < 6; ++i) m.u_b[i] = u[b0 + i];

  // G = g M s_z: gravity acts like a uniform upward acceleration g.  Only for laws that
  // read it; the others see NaN.
  if (inputs_.G) {
    matter.multiplyByM(s, s_z_, Ms);
    for (int i = 0; i < 6; ++i) m.G_b[i] = m.g * Ms[b0 + i];
    for (int k = 0; k < n; ++k) m.G_j[k] = m.g * Ms[u_[k]];
  } else {
    m.G_b.setConstant(kNaN);
    m.G_j.setConstant(kNaN);
  }

  // Contacts: per foot point p_i, material velocity v_i, force F_i on the robot.
  const auto& feet = sys_.feet;
  m.foot_force.setZero();
  m.foot_in_contact.setZero();
  const int nf = nf_;
  // foot_p_rel holds the absolute foot point p_i until p_c is subtracted below; with
  // no contact it is the sphere's lowest point.
  auto p_foot = [&](int i) {
    return Vec3(m.foot_p_rel(0, i), m.foot_p_rel(1, i), m.foot_p_rel(2, i));
  };
  for (int i = 0; i < nf; ++i) {
    const SimTK::MobilizedBody& b = *foot_mobods_[i];
    const Vec3 p =
        b.findStationLocationInGround(s, feet[i].centre_B) - Vec3(0, 0, feet[i].radius);
    m.foot_p_rel.col(i) = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  if (rigid)
    for (int i = 0; i < nf; ++i) {
      const SimTK::MobilizedBody& b = *foot_mobods_[i];
      const Vec3 p = b.findStationLocationInGround(s, ball(i).getPointOnBody2(s));
      m.foot_p_rel.col(i) = Eigen::Vector3d(p[0], p[1], p[2]);
      m.foot_force.col(i) = rigid->col(i);
      m.foot_in_contact[i] = 1;
    }
  if (ground) {
    std::fill(ground->fz.begin(), ground->fz.end(), 0.0);
    ground->P = 0;
  }
  forEachGroundContact(sys_, s, [&](const GroundTouch& c) {
    int i = 0;
    while (i < nf && feet[i].body != c.body) ++i;
    if (i == nf) {  // a body's contact, not a foot's
      if (ground) bodyContact(s, c, *ground);
      return;
    }
    const Vec3& F = c.force[1];
    m.foot_force.col(i) += Eigen::Vector3d(F[0], F[1], F[2]);
    m.foot_in_contact[i] = 1;
    m.foot_p_rel.col(i) = Eigen::Vector3d(c.point[0], c.point[1], c.point[2]);
  });

  // Per foot: material velocity at the contact point, and positions relative to the CoM.
  for (int i = 0; i < nf; ++i) {
    const SimTK::MobilizedBody& b = *foot_mobods_[i];
    const Vec3 p_i = p_foot(i);
    const Vec3 v_i = b.findStationVelocityInGround(s, b.findStationAtGroundPoint(s, p_i));
    const Vec3 r = p_i - p_c;
    m.foot_p_rel.col(i) = Eigen::Vector3d(r[0], r[1], r[2]);
    m.foot_v_rel.col(i) = Eigen::Vector3d(v_i[0] - v_c[0], v_i[1] - v_c[1], v_i[2] - v_c[2]);
  }
  m.f_g = -m.foot_force.rowwise().sum();
  contactTerms(s, p_c, m, F_bodies, gen);
}

void ControllerHost::Impl::estimateContactTerms(const State& s, control::Measurement& m,
                                                SimTK::Vector_<SpatialVec>& F_bodies,
                                                SimTK::Vector& gen) const {
  Vec3 p_c, v_c;
  massCentre(s, p_c, v_c);
  contactTerms(s, p_c, m, F_bodies, gen);
}

// Whole-body contact: one ground force on a body that is not a foot's (outside the
// measurement, the law and Π), added to its vertical force and to P_body = Σ (M·ω +
// F·v_p), F and M the force and the moment about the contact point p (onto the robot),
// v_p the body's material velocity there.
void ControllerHost::Impl::bodyContact(const State& s, const GroundTouch& c, BodyGround& ground) const {
  const SimTK::MobilizedBody& b = sys_.matter().getMobilizedBody(c.body);
  const Vec3 v = b.findStationVelocityInGround(s, b.findStationAtGroundPoint(s, c.point));
  ground.P += ~c.force[0] * b.getBodyAngularVelocity(s) + ~c.force[1] * v;
  ground.fz[c.body] += c.force[1][2];
}

// p_c and v_c from the bodies' masses and mass-centre stations (as Simbody's
// calcSystemMassCenterLocation/VelocityInGround, without their per-call set-up).
void ControllerHost::Impl::massCentre(const State& s, Vec3& p_c, Vec3& v_c) const {
  p_c = v_c = Vec3(0);
  for (std::size_t k = 0; k < sys_.bodies.size(); ++k) {
    const BodyMass& bm = sys_.bodies[k];
    const SimTK::MobilizedBody& b = *body_mobods_[k];
    const SimTK::Transform& X = b.getBodyTransform(s);
    const SimTK::SpatialVec& V = b.getBodyVelocity(s);
    const Vec3 r = X.R() * bm.com_B;
    p_c += bm.mass * (X.p() + r);
    v_c += bm.mass * (V[1] + V[0] % r);
  }
  p_c /= mass_;
  v_c /= mass_;
}

// h = Σ J_iᵀ F_i and J_cᵀ f_g = -Σ J_ciᵀ F_i from the per-foot forces and points of
// `m` (the exact ones, or a GAF estimate's), each with one Jacobian-transpose product,
// for the laws that read them (NaN for the others).
void ControllerHost::Impl::contactTerms(const State& s, const Vec3& p_c, control::Measurement& m,
                                        SimTK::Vector_<SpatialVec>& F_bodies,
                                        SimTK::Vector& gen) const {
  if (!inputs_.h) {
    m.h_b.setConstant(kNaN);
    m.h_j.setConstant(kNaN);
  }
  if (!inputs_.JcT_fg) m.JcT_fg.setConstant(kNaN);
  if (!inputs_.h && !inputs_.JcT_fg) return;
  const SimTK::SimbodyMatterSubsystem& matter = sys_.matter();
  const auto& feet = sys_.feet;
  const int n = n_, nf = nf_, b0 = base_u_;
  // The contact forces as spatial forces at the body origins.
  F_bodies.setToZero();
  Eigen::Vector3d F_sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < nf; ++i) {
    const SimTK::MobilizedBody& b = *foot_mobods_[i];
    const Vec3 p_i = p_c + Vec3(m.foot_p_rel(0, i), m.foot_p_rel(1, i), m.foot_p_rel(2, i));
    const Vec3 F(m.foot_force(0, i), m.foot_force(1, i), m.foot_force(2, i));
    F_bodies[feet[i].body] += SpatialVec((p_i - b.getBodyOriginLocation(s)) % F, F);
    F_sum += m.foot_force.col(i);
  }
  if (inputs_.h) {
    matter.multiplyBySystemJacobianTranspose(s, F_bodies, gen);
    for (int i = 0; i < 6; ++i) m.h_b[i] = gen[b0 + i];
    for (int k = 0; k < n; ++k) m.h_j[k] = gen[u_[k]];
  }
  if (!inputs_.JcT_fg) return;
  // J_cᵀ f_g = -Σ (J_i - J_com)ᵀ F_i, joint columns: subtract ΣF spread over the
  // bodies' mass centres in proportion to their mass (J_comᵀ ΣF), then apply Jᵀ.
  const Vec3 Fs(F_sum.x(), F_sum.y(), F_sum.z());
  for (std::size_t k = 0; k < sys_.bodies.size(); ++k) {
    const BodyMass& bm = sys_.bodies[k];
    const Vec3 Fb = (bm.mass / m.mass) * Fs;
    // The mass centre's offset from the body origin, in Ground.
    const Vec3 r = body_mobods_[k]->getBodyRotation(s) * bm.com_B;
    F_bodies[bm.body] -= SpatialVec(r % Fb, Fb);
  }
  matter.multiplyBySystemJacobianTranspose(s, F_bodies, gen);
  for (int k = 0; k < n; ++k) m.JcT_fg[k] = -gen[u_[k]];
}

}  // namespace walker::host
