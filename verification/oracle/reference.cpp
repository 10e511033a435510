#include <walker/verification/oracle/reference.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace walker::verify {

using SimTK::MobilizedBodyIndex;
using SimTK::State;
using SimTK::Vec3;

void denseMeasurement(const host::LeggedSystem& sys, const control::Reference* reference,
                      const State& s, control::Measurement& m, DenseScratch& w,
                      const Eigen::Matrix3Xd* foot_forces) {
  const SimTK::SimbodyMatterSubsystem& matter = sys.matter();
  const int n = sys.jointCount();
  const int nu = s.getNU();
  const SimTK::Vector& u = s.getU();
  // The mobilizers' indices from the State itself (not the host's).
  std::vector<SimTK::UIndex> ju(n);
  m.t = s.getTime();
  for (int k = 0; k < n; ++k) {
    const SimTK::MobilizedBody& mb = matter.getMobilizedBody(sys.joints[k].body);
    ju[k] = mb.getFirstUIndex(s);
    m.q[k] = s.getQ()[mb.getFirstQIndex(s)];
    m.qdot[k] = u[ju[k]];
  }
  if (reference)
    reference->evaluate(m.t, m.q_des, m.qdot_des);
  else
    for (int k = 0; k < n; ++k) m.q_des[k] = sys.posture[k], m.qdot_des[k] = 0;
  m.mass = matter.calcSystemMass(s);
  m.g = sys.gravity;
  const int b0 = matter.getMobilizedBody(sys.base).getFirstUIndex(s);
  for (int i = 0; i < 6; ++i) m.u_b[i] = u[b0 + i];

  // G = g M s_z with the dense mass matrix; s_z moves the Free base up at 1 m/s.
  matter.calcM(s, w.M);
  SimTK::Vector s_z(nu, 0.0);
  s_z[b0 + 5] = 1.0;
  w.Msz = w.M * s_z;
  for (int i = 0; i < 6; ++i) m.G_b[i] = m.g * w.Msz[b0 + i];
  for (int k = 0; k < n; ++k) m.G_j[k] = m.g * w.Msz[ju[k]];

  // The CoM Jacobian: the mass-weighted station Jacobians of the bodies' mass centres.
  const int nb = matter.getNumBodies();
  if (static_cast<int>(w.com_bodies.size()) != nb - 1) {
    w.com_bodies.clear();
    for (MobilizedBodyIndex b(1); b < nb; ++b) w.com_bodies.push_back(b);
    w.com_stations.resize(nb - 1);
  }
  for (int k = 0; k < nb - 1; ++k)
    w.com_stations[k] = matter.getMobilizedBody(w.com_bodies[k]).getBodyMassCenterStation(s);
  matter.calcStationJacobian(s, w.com_bodies, w.com_stations, w.Jcom);  // 3(nb-1) x nu
  SimTK::Matrix Jc(3, nu);
  Jc = 0;
  Vec3 p_c(0);
  for (int k = 0; k < nb - 1; ++k) {
    const SimTK::MobilizedBody& b = matter.getMobilizedBody(w.com_bodies[k]);
    const double wk = b.getBodyMass(s) / m.mass;
    Jc += wk * w.Jcom(3 * k, 0, 3, nu);
    p_c += wk * b.findStationLocationInGround(s, w.com_stations[k]);
  }
  const SimTK::Vector vc = Jc * u;
  m.v_c = Eigen::Vector3d(vc[0], vc[1], vc[2]);

  // Contact forces and points from the system's contacts (host::forEachGroundContact); a
  // foot out of contact gets zero force at its sphere's lowest point.
  const auto& feet = sys.feet;
  const int nf = sys.footCount();
  m.foot_force.setZero();
  m.foot_in_contact.setZero();
  std::vector<Vec3> p(nf);
  for (int i = 0; i < nf; ++i)
    p[i] = matter.getMobilizedBody(feet[i].body).findStationLocationInGround(s, feet[i].centre_B) -
           Vec3(0, 0, feet[i].radius);
  const bool rigid = !sys.foot_constraints.empty();
  for (int i = 0; rigid && i < nf; ++i) {
    const auto& ball = SimTK::Constraint::Ball::downcast(matter.getConstraint(sys.foot_constraints[i]));
    const SimTK::MobilizedBody& b = matter.getMobilizedBody(feet[i].body);
    p[i] = b.findStationLocationInGround(s, ball.getPointOnBody2(s));
    m.foot_in_contact[i] = 1;
    if (foot_forces) {
      m.foot_force.col(i) = foot_forces->col(i);
      continue;
    }
    // The constraint's forces on its bodies (Ground and the foot), in Ground, as Simbody
    // books them: on the left-hand side of M u̇ = f - Gᵀλ, so the force applied is minus.
    SimTK::Vector_<SimTK::SpatialVec> body_forces;
    SimTK::Vector mobility_forces;
    ball.getConstraintForcesAsVectors(s, body_forces, mobility_forces);
    for (SimTK::ConstrainedBodyIndex c(0); c < ball.getNumConstrainedBodies(); ++c)
      if (ball.getMobilizedBodyFromConstrainedBody(c).getMobilizedBodyIndex() == feet[i].body) {
        const Vec3 F = -body_forces[c][1];
        m.foot_force.col(i) = Eigen::Vector3d(F[0], F[1], F[2]);
      }
  }
  host::forEachGroundContact(sys, s, [&](const host::GroundTouch& c) {
    for (int i = 0; i < nf; ++i) {
      if (feet[i].body != c.body) continue;
      const Vec3& F = c.force[1];
      m.foot_force.col(i) += Eigen::Vector3d(F[0], F[1], F[2]);
      m.foot_in_contact[i] = 1;
      p[i] = c.point;
    }
  });

  // h, J_cᵀf_g and the foot velocities with one dense station Jacobian per foot.
  w.h.resize(nu);
  w.h = 0;
  SimTK::Vector JcT(nu, 0.0);
  Eigen::Vector3d F_sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < nf; ++i) {
    const SimTK::MobilizedBody& b = matter.getMobilizedBody(feet[i].body);
    matter.calcStationJacobian(s, feet[i].body, b.findStationAtGroundPoint(s, p[i]), w.J);
    SimTK::Vector F(3);
    for (int a = 0; a < 3; ++a) F[a] = m.foot_force(a, i);
    w.h += ~w.J * F;
    JcT -= ~(w.J - Jc) * F;
    w.v = w.J * u;
    const Vec3 r = p[i] - p_c;
    m.foot_p_rel.col(i) = Eigen::Vector3d(r[0], r[1], r[2]);
    m.foot_v_rel.col(i) = Eigen::Vector3d(w.v[0] - vc[0], w.v[1] - vc[1], w.v[2] - vc[2]);
    F_sum += m.foot_force.col(i);
  }
  m.f_g = -F_sum;
  for (int i = 0; i < 6; ++i) m.h_b[i] = w.h[b0 + i];
  for (int k = 0; k < n; ++k) {
    m.h_j[k] = w.h[ju[k]];
    m.JcT_fg[k] = JcT[ju[k]];
  }
}

Difference measurementDifference(const control::Measurement& a, const control::Measurement& ref,
                                 const control::Inputs& inputs) {
  Difference d;
  auto fold = [&d](const auto& x, const auto& y) {
    for (Eigen::Index i = 0; i < y.size(); ++i) {
      const double diff = std::abs(x.data()[i] - y.data()[i]);
      d.max_abs = std::isnan(diff) ? std::numeric_limits<double>::infinity()
                                   : std::max(d.max_abs, diff);
      d.scale = std::max(d.scale, std::abs(y.data()[i]));
    }
  };
  fold(a.q, ref.q);
  fold(a.qdot, ref.qdot);
  fold(a.q_des, ref.q_des);
  fold(a.qdot_des, ref.qdot_des);
  fold(a.v_c, ref.v_c);
  fold(a.u_b, ref.u_b);
  fold(a.f_g, ref.f_g);
  fold(a.foot_force, ref.foot_force);
  fold(a.foot_p_rel, ref.foot_p_rel);
  fold(a.foot_v_rel, ref.foot_v_rel);
  if (inputs.G) fold(a.G_b, ref.G_b), fold(a.G_j, ref.G_j);
  if (inputs.h) fold(a.h_b, ref.h_b), fold(a.h_j, ref.h_j);
  if (inputs.JcT_fg) fold(a.JcT_fg, ref.JcT_fg);
  return d;
}

Eigen::VectorXd referenceLimits(const Eigen::VectorXd& tau, const Eigen::VectorXd& qdot,
                                const Eigen::VectorXd& torque_limit,
                                const Eigen::VectorXd& speed_limit) {
  Eigen::VectorXd out = tau;
  for (Eigen::Index k = 0; k < tau.size(); ++k) {
    out[k] = std::min(torque_limit[k], std::max(-torque_limit[k], tau[k]));
    if (out[k] * qdot[k] > 0)
      out[k] *= std::max(0.0, 1.0 - std::abs(qdot[k]) / speed_limit[k]);
  }
  return out;
}

}  // namespace walker::verify
