// What every law shares: the ids and names, the parameters and their validation, the common
// part (jointPd) and the PSS term (applyPss), and the dispatch to a law's own file.  Each
// law, with its claim and the claim's derivation, is one file in controller/laws/
// (law_file.hpp); this file knows none of them by name.
//
// Every law's claim is derived from
//   (W)  KE' = q̇ᵀτ_applied + P_c - m g ż_c                      (work-energy theorem)
//   (S)  d/dt ½eᵀK_P e = (q̇_d - q̇)ᵀK_P e + ½eᵀK̇_P e
//   (Π)  q̇ᵀτ_applied = q̇ᵀτ_rest + σ + Π                         (definition of Π)
// With τ_rest = K_P e - K_D q̇ + t (t the law's joint terms) these give, for Q = KE + ½eᵀK_P e,
//   (Q)  Q' = -q̇ᵀK_D q̇ + q̇ᵀt + σ + Π + P_c - m g ż_c + q̇_dᵀK_P e + ½eᵀK̇_P e,
// and the identities
//   (G)  u_bᵀG_b + q̇ᵀG_j = m g ż_c          (H)  u_bᵀh_b + q̇ᵀh_j = P_c
//   (J)  q̇ᵀJ_cᵀf_g = P_rot - P_rel          (F)  v_c·f_g = -Σ F_i·v_c = P_rel - P_c
// reduce each law's Q' to its closure (the law's file writes its reduction beside its claim).
// Regulation laws assume q̇_d = 0 (q_d constant); if the host moves q_d under them, their
// closure misses ∫q̇_dᵀK_P e dt.
#include <walker/controller/laws.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <walker/controller/law_table.hpp>

namespace walker::control {

// ---------------------------------------------------------------------------------------
// Ids and names

const std::array<LawId, kBuiltinLawCount>& allLaws() {
  static const std::array<LawId, kBuiltinLawCount> ids = {{
#define WALKER_LAW(name, equation) LawId::name,
#include <walker/controller/laws/list.hpp>
#undef WALKER_LAW
  }};
  return ids;
}

const std::array<LawId, kPaperLawCount>& paperLaws() {
  static const std::array<LawId, kPaperLawCount> ids = [] {
    std::array<LawId, kPaperLawCount> t{};
    std::size_t k = 0;
#define WALKER_LAW(name, equation) \
  if ((equation) != 0) t[k++] = LawId::name;
#include <walker/controller/laws/list.hpp>
#undef WALKER_LAW
    return t;
  }();
  return ids;
}

const char* toString(LawId id) {
  const LawEntry* entry = findLawEntry(id);
  return entry ? entry->name.c_str() : "?";
}

LawId parseLawId(const std::string& s) {
  for (LawId id : allLaws())
    if (s == toString(id)) return id;
  for (LawId id : registeredLaws())
    if (s == lawEntry(id).name) return id;
  std::string valid;
  for (const std::string& name : lawNames()) {
    if (!valid.empty()) valid += ", ";
    valid += name;
  }
  throw std::invalid_argument("unknown law id '" + s + "': expected one of " + valid);
}

const LawInfo& lawInfo(LawId id) {
  return lawEntry(id).info;  // built in or registered, or std::invalid_argument
}

// ---------------------------------------------------------------------------------------
// Parameters

Gains Gains::defaults(int n) {
  Gains g;
  g.K_P = Eigen::VectorXd::Constant(n, 2.0);
  g.K_D = Eigen::VectorXd::Constant(n, 0.05);
  g.K_j = Eigen::VectorXd::Constant(n, 1e-3);
  g.K_F = Vector6d::Constant(1e-3);
  g.K_c = Eigen::Vector3d::Constant(1e-3);
  return g;
}

namespace {

[[noreturn]] void reject(const std::string& field, double value, const std::string& expected) {
  std::ostringstream os;
  os << field << " = " << value << ": expected " << expected;
  throw std::invalid_argument(os.str());
}

void checkSize(const char* field, const Eigen::VectorXd& x, int n) {
  if (x.size() != n) {
    std::ostringstream os;
    os << field << " has size " << x.size() << ": expected n_joints = " << n;
    throw std::invalid_argument(os.str());
  }
}

/// Every element finite and > 0 (positive) or >= 0 (nonnegative).
template <class V>
void checkElements(const char* field, const V& x, bool strictly_positive) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double xi = x[i];
    const bool ok = std::isfinite(xi) && (strictly_positive ? xi > 0 : xi >= 0);
    if (!ok)
      reject(std::string(field) + "[" + std::to_string(i) + "]", xi,
             strictly_positive ? "> 0" : ">= 0");
  }
}

}  // namespace

void validate(const LawParams& p, int n_joints) {
  lawEntry(p.id);  // an unknown id throws, naming it
  if (n_joints <= 0) reject("n_joints", n_joints, "> 0");
  const Gains& g = p.gains;
  checkSize("gains.K_P", g.K_P, n_joints);
  checkSize("gains.K_D", g.K_D, n_joints);
  checkSize("gains.K_j", g.K_j, n_joints);
  checkElements("gains.K_P", g.K_P, true);
  checkElements("gains.K_D", g.K_D, true);
  checkElements("gains.K_j", g.K_j, false);
  checkElements("gains.K_F", g.K_F, false);
  checkElements("gains.K_c", g.K_c, false);

  if (!(std::isfinite(p.pss.eps) && p.pss.eps > 0)) reject("pss.eps", p.pss.eps, "> 0");
  if (!(p.pss.budget >= 0)) reject("pss.budget", p.pss.budget, ">= 0 (0 = no budget)");
  const LawEntry& law = lawEntry(p.id);
  if (law.state.needs_budget && !(p.pss.budget > 0))
    reject("pss.budget", p.pss.budget,
           "> 0 for law " + law.name + " (its feasibility needs a budget)");

  const Law36Params& k = p.law36;
  if (!(k.kappa_min > 0 && k.kappa_min <= 1))
    reject("law36.kappa_min", k.kappa_min, "0 < kappa_min <= 1");
  if (!(std::isfinite(k.kappa_rate_max) && k.kappa_rate_max > 0))
    reject("law36.kappa_rate_max", k.kappa_rate_max, "> 0");
  if (!(std::isfinite(k.kappa_rise_max) && k.kappa_rise_max > 0))
    reject("law36.kappa_rise_max", k.kappa_rise_max, "> 0");
  if (k.torque_limits.size() != 0 && k.torque_limits.size() != n_joints)
    reject("law36.torque_limits size", static_cast<double>(k.torque_limits.size()),
           "0 or the joint count " + std::to_string(n_joints));
  for (Eigen::Index i = 0; i < k.torque_limits.size(); ++i)
    if (!(k.torque_limits[i] > 0))
      reject("law36.torque_limits[" + std::to_string(i) + "]", k.torque_limits[i], "> 0");
}

// ---------------------------------------------------------------------------------------
// Evaluation

Evaluation::Evaluation(int n)
    : e(Eigen::VectorXd::Zero(n)),
      tau(Eigen::VectorXd::Zero(n)),
      tau_rest(Eigen::VectorXd::Zero(n)),
      tau_pss(Eigen::VectorXd::Zero(n)),
      v(Eigen::VectorXd::Zero(n)) {}

// The common part and the PSS term, public for the laws of your own (law_table.hpp).  Every
// vector expression below is coefficient-wise and assigned into the preallocated vectors
// of `out`, so Eigen creates no temporaries: nothing allocates.

void jointPd(const Gains& g, const Measurement& m, double kappa, Evaluation& out) {
  out.e = m.q_des - m.q;
  out.tau_rest = kappa * g.K_P.cwiseProduct(out.e) - g.K_D.cwiseProduct(m.qdot);
  out.spring_energy = 0.5 * kappa * out.e.cwiseAbs2().dot(g.K_P);
  out.D_rate = m.qdot.cwiseAbs2().dot(g.K_D);
  out.sigma = out.sigma_applied = out.pss_power = 0;
  out.pss_active = false;
  out.a_f = out.a_j = out.a_c = 0;
  out.f_v = out.p_s = 0;
  out.kappa = kappa;
  out.kappa_dot = out.U_rate = 0;
}

void applyPss(const PssParams& pss, double sigma, const Measurement& m, Evaluation& out) {
  out.pss_active = pssVector(pss, m.qdot, out.v);
  const double S = pssSigmaBound(pss.budget, out.v);
  out.sigma = sigma;
  out.sigma_applied = std::clamp(sigma, -S, S);
  out.tau_pss = out.sigma_applied * out.v;
  out.tau = out.tau_rest + out.tau_pss;
  out.pss_power = m.qdot.dot(out.tau_pss);
}

namespace {

void ensureSized(int n, Evaluation& out) {
  if (out.e.size() != n || out.tau.size() != n || out.tau_rest.size() != n ||
      out.tau_pss.size() != n || out.v.size() != n)
    out = Evaluation(n);  // allocates once, on the first call with an unsized record
}

}  // namespace

void evaluate(const LawParams& p, const Measurement& m, const LawState& s, Evaluation& out) {
  ensureSized(m.jointCount(), out);
  const LawEntry& law = lawEntry(p.id);
  if (law.builtin)
    law.function(p, m, s, out);  // the law's own file (controller/laws/), called directly
  else
    law.evaluate(p, m, s, out);  // a registered law, through its checked wrapper
}

}  // namespace walker::control
