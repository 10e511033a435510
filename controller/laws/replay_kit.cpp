// The replay kit (law_file.hpp): what a law's reference needs, written from the definitions
// of docs/theory.md sections 3-4, independent of jointPd, applyPss and controller/pss.cpp,
// which the replay checks.  Slow on purpose: it runs at output samples only.
#include <walker/controller/laws/law_file.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace walker::control::replay {
namespace {

/// The PSS vector v of docs/theory.md section 3, written from its definition.
void pssVector(const PssParams& p, const Eigen::VectorXd& qd, Eigen::VectorXd& v, bool& active) {
  const int n = static_cast<int>(qd.size());
  v.setZero(n);
  double n2 = 0;
  for (int i = 0; i < n; ++i) n2 += qd[i] * qd[i];
  switch (p.form) {
    case PssForm::paper: {  // (2): v_i = 1/(r q̇_i) on A = {|q̇_i| > ε}
      int r = 0;
      for (int i = 0; i < n; ++i) r += std::abs(qd[i]) > p.eps;
      for (int i = 0; i < n; ++i)
        if (std::abs(qd[i]) > p.eps) v[i] = 1.0 / (r * qd[i]);
      active = r > 0;
      return;
    }
    case PssForm::min_norm:  // v = q̇/|q̇|² above ε
      active = n2 > p.eps * p.eps;
      if (active) v = qd / n2;
      return;
    case PssForm::regularized:  // v = q̇/max(|q̇|², ε²)
      active = n2 >= p.eps * p.eps;
      if (n2 > 0 || p.eps > 0) v = qd / std::max(n2, p.eps * p.eps);
      return;
  }
}

}  // namespace

Terms terms(const LawParams& p, const Measurement& m, double kappa, const JointTerms& joint) {
  const int n = m.jointCount();
  const Gains& g = p.gains;
  Terms t;
  t.e = m.q_des - m.q;
  t.KP = kappa * g.K_P;
  for (int i = 0; i < 6; ++i) t.a_f += g.K_F[i] * m.u_b[i] * m.u_b[i];
  for (int i = 0; i < 3; ++i) t.a_c += g.K_c[i] * m.v_c[i] * m.v_c[i], t.vcfg += m.v_c[i] * m.f_g[i];
  for (int k = 0; k < n; ++k)
    t.a_j += g.K_j[k] * t.e[k] * t.e[k], t.track += m.qdot_des[k] * t.KP[k] * t.e[k];
  t.mgz = m.mass * m.g * m.v_c[2];
  if (joint.G)
    for (int i = 0; i < 6; ++i) t.ubG += m.u_b[i] * m.G_b[i];
  if (joint.minus_h)
    for (int i = 0; i < 6; ++i) t.ubh += m.u_b[i] * m.h_b[i];
  return t;
}

ReferenceTorque torque(const LawParams& p, const Measurement& m, const Terms& t,
                       const JointTerms& joint, double sigma, const PssUse& pss) {
  const int n = m.jointCount();
  const Gains& g = p.gains;
  Eigen::VectorXd tau_rest(n);
  double rest_scale = 0;
  for (int k = 0; k < n; ++k) {
    const double G = joint.G ? m.G_j[k] : 0, h = joint.minus_h ? m.h_j[k] : 0,
                 J = joint.JcT_fg ? m.JcT_fg[k] : 0;
    tau_rest[k] = t.KP[k] * t.e[k] - g.K_D[k] * m.qdot[k] + G - h + J;
    rest_scale = std::max(rest_scale, std::abs(t.KP[k] * t.e[k]) + std::abs(g.K_D[k] * m.qdot[k]) +
                                          std::abs(G) + std::abs(h) + std::abs(J));
  }
  Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
  bool active = false;
  if (pss.on) pssVector(p.pss, m.qdot, v, active);
  const double vmax = v.cwiseAbs().maxCoeff();
  double S = std::numeric_limits<double>::infinity();
  if (p.pss.budget > 0 && vmax > 0) S = p.pss.budget / vmax;
  if (pss.actuator_headroom)  // on real actuators the headroom each has left bounds σ too
    for (Eigen::Index k = 0; k < p.law36.torque_limits.size(); ++k)
      if (v[k] != 0)
        S = std::min(S, std::max(0.0, p.law36.torque_limits[k] - std::abs(tau_rest[k])) /
                            std::abs(v[k]));
  const double sigma_applied = pss.on ? std::clamp(sigma, -S, S) : 0.0;
  ReferenceTorque r;
  r.tau = tau_rest + sigma_applied * v;
  const double sigma_scale = std::abs(t.ubG) + std::abs(t.ubh) + std::abs(t.track) +
                             std::abs(t.vcfg) + std::abs(t.mgz) + t.a_f + t.a_j + t.a_c;
  r.scale = std::max(1.0, rest_scale + vmax * sigma_scale);
  return r;
}

}  // namespace walker::control::replay
