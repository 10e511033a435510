// The paper's control laws as pure, allocation-free functions of a Measurement
// (docs/theory.md section 4), and the claims they make (docs/theory.md section 5).
//
// Notation: e = q_d - q_j, τ = K_P e - K_D q̇ + (law terms) + v σ_applied,
// a_f = u_bᵀK_F u_b, a_j = eᵀK_j e, a_c = v_cᵀK_c v_c.
//
// Every claim below is derived from
//   (W)  KE' = q̇ᵀτ_applied + P_c - m g ż_c                      (work-energy theorem)
//   (S)  d/dt ½eᵀK_P e = (q̇_d - q̇)ᵀK_P e + ½eᵀK̇_P e
//   (Π)  q̇ᵀτ_applied = q̇ᵀτ_rest + σ + Π                         (definition of Π)
// With τ_rest = K_P e - K_D q̇ + t (t the law's joint terms) these give, for Q = KE + ½eᵀK_P e,
//   (Q)  Q' = -q̇ᵀK_D q̇ + q̇ᵀt + σ + Π + P_c - m g ż_c + q̇_dᵀK_P e + ½eᵀK̇_P e,
// and the identities
//   (G)  u_bᵀG_b + q̇ᵀG_j = m g ż_c          (H)  u_bᵀh_b + q̇ᵀh_j = P_c
//   (J)  q̇ᵀJ_cᵀf_g = P_rot - P_rel          (F)  v_c·f_g = -Σ F_i·v_c = P_rel - P_c
// reduce each law's Q' to its closure.  Regulation laws assume q̇_d = 0 (q_d constant);
// if the host moves q_d under them, their closure misses ∫q̇_dᵀK_P e dt.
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

const std::array<LawId, 10>& allLaws() {
  static const std::array<LawId, 10> ids = {LawId::pd,   LawId::eq2,  LawId::eq8,  LawId::eq10,
                                            LawId::eq12, LawId::eq15, LawId::eq22, LawId::eq25,
                                            LawId::eq27, LawId::eq36};
  return ids;
}

const std::array<LawId, 9>& paperLaws() {
  static const std::array<LawId, 9> ids = {LawId::eq2,  LawId::eq8,  LawId::eq10,
                                           LawId::eq12, LawId::eq15, LawId::eq22,
                                           LawId::eq25, LawId::eq27, LawId::eq36};
  return ids;
}

const char* toString(LawId id) {
  switch (id) {
    case LawId::pd: return "pd";
    case LawId::eq2: return "eq2";
    case LawId::eq8: return "eq8";
    case LawId::eq10: return "eq10";
    case LawId::eq12: return "eq12";
    case LawId::eq15: return "eq15";
    case LawId::eq22: return "eq22";
    case LawId::eq25: return "eq25";
    case LawId::eq27: return "eq27";
    case LawId::eq36: return "eq36";
  }
  const LawEntry* registered = findLawEntry(id);
  return registered ? registered->name.c_str() : "?";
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

// ---------------------------------------------------------------------------------------
// Claims (docs/theory.md section 5).  Each closure's one-line derivation from (Q) is beside it.

namespace {

Claim passivity(int eq, Supply closure, Supply literal, bool literal_minus_W_rot,
                const char* literal_text, const char* accounted_text) {
  Claim c;
  c.kind = Claim::Kind::passivity;
  c.paper_equation = eq;
  c.closure_supply = closure;
  c.literal_supply = literal;
  c.literal_minus_W_rot = literal_minus_W_rot;
  c.literal = literal_text;
  c.accounted = accounted_text;
  return c;
}

Claim lyapunov(int eq, bool A_f, bool A_j, bool A_c, bool W_rot, bool U,
               const char* literal_text, const char* accounted_text) {
  Claim c;
  c.kind = Claim::Kind::lyapunov;
  c.paper_equation = eq;
  c.closure_supply = Supply::none;
  c.A_f = A_f;
  c.A_j = A_j;
  c.A_c = A_c;
  c.W_rot = W_rot;
  c.U = U;
  c.literal = literal_text;
  c.accounted = accounted_text;
  return c;
}

// What the laws read beyond the always-measured fields (Inputs).
constexpr Inputs kReadsG{true, false, false};
constexpr Inputs kReadsGh{true, true, false};
constexpr Inputs kReadsJ{false, false, true};

std::array<LawInfo, 10> makeLawInfo() {
  std::array<LawInfo, 10> t{};

  // pd: no PSS, no claim.  (Q) gives Q' = -q̇ᵀK_D q̇ + q̇ᵀG_j + P_c - m g ż_c
  //     = -q̇ᵀK_D q̇ + P_c - u_bᵀG_b by (G): the base's gravity power is not a ledger term.
  {
    Claim c;
    c.literal = "(none)";
    c.accounted = "(none)";
    t[0] = {LawId::pd, 0, false, false, false, "model-based, regulation (joint PD + gravity)",
            "(no PSS)", "+G_j", c, kReadsG};
  }

  // (2): t = G_j, σ = u_bᵀG_b.  q̇ᵀG_j + u_bᵀG_b - m g ż_c = 0 by (G), q̇_d = 0, K̇_P = 0:
  //      Q' = -q̇ᵀK_D q̇ + P_c + Π  =>  ΔQ + D_j - W_c - Π = 0.
  //      Literal (7): q̇_fbᵀ[J_cbᵀ; J_cjᵀ]f_p = uᵀh = P_c (H), so ΔQ <= W_c.
  t[1] = {LawId::eq2, 2, false, false, true, "model-based, regulation", "u_b^T G_b", "+G_j",
          passivity(7, Supply::W_c, Supply::W_c, false, "dQ <= W_c", "dQ <= W_c + Pi"), kReadsG};

  // (8): t = G_j - h_j, σ = u_bᵀG_b - u_bᵀh_b.  (G) cancels gravity, (H) cancels P_c:
  //      Q' = -q̇ᵀK_D q̇ + Π  =>  ΔQ + D_j - Π = 0; literal (9): V' = -q̇ᵀK_D q̇ <= 0.
  t[2] = {LawId::eq8, 8, false, false, true, "model-based, regulation",
          "u_b^T G_b - u_b^T h_b", "+G_j - h_j",
          lyapunov(9, false, false, false, false, false, "V non-increasing (9)",
                   "V - Pi non-increasing"), kReadsGh};

  // (10): as (8) with σ -= a_f + a_j:
  //      Q' = -q̇ᵀK_D q̇ - a_f - a_j + Π  =>  ΔQ + D_j + A_f + A_j - Π = 0; literal (11).
  t[3] = {LawId::eq10, 10, false, false, true, "model-based, regulation",
          "u_b^T G_b - u_b^T h_b - a_f - a_j", "+G_j - h_j",
          lyapunov(11, true, true, false, false, false, "V non-increasing (11)",
                   "V - Pi non-increasing"), kReadsGh};

  // (12): t = G_j, σ = u_bᵀG_b - q̇_dᵀK_P e.  (G) cancels gravity, -q̇_dᵀK_P e cancels
  //      (S)'s q̇_dᵀK_P e:  Q' = -q̇ᵀK_D q̇ + P_c + Π  =>  ΔQ + D_j - W_c - Π = 0; (7).
  t[4] = {LawId::eq12, 12, false, true, true, "model-based, tracking",
          "u_b^T G_b - qdot_d^T K_P e", "+G_j",
          passivity(7, Supply::W_c, Supply::W_c, false, "dQ <= W_c", "dQ <= W_c + Pi"), kReadsG};

  // (15): t = G_j - h_j, σ = u_bᵀG_b - u_bᵀh_b - q̇_dᵀK_P e - a_f - a_j.  (G), (H) and the
  //      q̇_d term cancel:  Q' = -q̇ᵀK_D q̇ - a_f - a_j + Π
  //      =>  ΔQ + D_j + A_f + A_j - Π = 0; literal (11).
  t[5] = {LawId::eq15, 15, false, true, true, "model-based, tracking",
          "u_b^T G_b - u_b^T h_b - qdot_d^T K_P e - a_f - a_j", "+G_j - h_j",
          lyapunov(11, true, true, false, false, false, "V non-increasing (11)",
                   "V - Pi non-increasing"), kReadsGh};

  // (22): t = 0, σ = m g ż_c cancels gravity directly; q̇_d = 0:
  //      Q' = -q̇ᵀK_D q̇ + P_c + Π  =>  ΔQ + D_j - W_c - Π = 0.
  //      Literal (24): -q̇_fdᵀ[I; J_cᵀ]f_g = -v_c·f_g - q̇ᵀJ_cᵀf_g
  //      = (P_c - P_rel) - (P_rot - P_rel) = P_c - P_rot by (F), (J): ΔQ <= W_c - W_rot.
  t[6] = {LawId::eq22, 22, true, false, true, "model-free, regulation", "m g zdot_c", "(none)",
          passivity(24, Supply::W_c, Supply::W_c, true, "dQ <= W_c - W_rot", "dQ <= W_c + Pi"),
          Inputs{}};

  // (25): t = 0, σ = v_c·f_g + m g ż_c.  Gravity cancels, v_c·f_g = P_rel - P_c (F):
  //      Q' = -q̇ᵀK_D q̇ + P_rel + Π  =>  ΔQ + D_j - W_rel - Π = 0.
  //      Literal (26): -q̇ᵀJ_cᵀf_g = P_rel - P_rot (J): ΔQ <= W_rel - W_rot.
  t[7] = {LawId::eq25, 25, true, false, true, "model-free, regulation",
          "v_c . f_g + m g zdot_c", "(none)",
          passivity(26, Supply::W_rel, Supply::W_rel, true, "dQ <= W_rel - W_rot",
                    "dQ <= W_rel + Pi"), Inputs{}};

  // (27): t = J_cᵀf_g, σ = v_c·f_g + m g ż_c - q̇_dᵀK_P e - a_c.  Gravity and q̇_d cancel;
  //      q̇ᵀJ_cᵀf_g + v_c·f_g + P_c = (P_rot - P_rel) + (P_rel - P_c) + P_c = P_rot (J), (F):
  //      Q' = -q̇ᵀK_D q̇ - a_c + P_rot + Π  =>  ΔQ + D_j + A_c - W_rot - Π = 0; literal (30).
  t[8] = {LawId::eq27, 27, true, true, true, "model-free, tracking",
          "v_c . f_g + m g zdot_c - qdot_d^T K_P e - a_c", "+J_c^T f_g",
          lyapunov(30, false, false, true, true, false, "V non-increasing (30)",
                   "V - W_rot - Pi non-increasing"), kReadsJ};

  // (36): as (27) with σ = f_v - p_s, f_v = (27)'s σ - a_j, K_P = κK_P,nom (K̇_P = κ̇K_P,nom):
  //      Q' = -q̇ᵀK_D q̇ - a_c - a_j + P_rot + Π + (½κ̇ eᵀK_P,nom e - p_s)
  //      =>  ΔQ + D_j + A_c + A_j - W_rot - Π - U = 0; literal (37).
  {
    Claim c = lyapunov(37, false, true, true, true, true, "V non-increasing (37)",
                       "V - W_rot - Pi - U+ non-increasing");
    c.storage = "V = KE + 1/2 e^T K_P e, K_P = kappa K_P,nom";
    t[9] = {LawId::eq36, 36, true, true, true, "model-free, tracking, feasible",
            "f_v - p_s, f_v = v_c . f_g + m g zdot_c - qdot_d^T K_P e - a_c - a_j",
            "+J_c^T f_g", c, kReadsJ};
  }
  return t;
}

}  // namespace

const LawInfo& lawInfo(LawId id) {
  static const std::array<LawInfo, 10> table = makeLawInfo();
  for (const LawInfo& info : table)
    if (info.id == id) return info;
  return lawEntry(id).info;  // a registered law, or std::invalid_argument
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
  if (!isBuiltinLaw(p.id)) lawEntry(p.id);  // an unknown id throws, naming it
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
  if (p.id == LawId::eq36 && !(p.pss.budget > 0))
    reject("pss.budget", p.pss.budget, "> 0 for law eq36 (its feasibility needs a budget)");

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

double a_f(const Gains& g, const Measurement& m) { return m.u_b.cwiseAbs2().dot(g.K_F); }
double a_j(const Gains& g, const Evaluation& out) { return out.e.cwiseAbs2().dot(g.K_j); }
double a_c(const Gains& g, const Measurement& m) { return m.v_c.cwiseAbs2().dot(g.K_c); }
/// q̇_dᵀK_P e with K_P = κ K_P,nom.
double qdotdKe(const Gains& g, const Measurement& m, double kappa, const Evaluation& out) {
  return kappa * m.qdot_des.cwiseProduct(g.K_P).dot(out.e);
}
/// v_c·f_g + m g ż_c, the model-free laws' gravity and GAF power.
double vcfg_mgzdot(const Measurement& m) { return m.v_c.dot(m.f_g) + m.mgzdot(); }

// --- the laws, one function per equation ---------------------------------------------------

/// Joint PD with gravity compensation: τ = K_P e - K_D q̇ + G_j.  No PSS, no claim.
void law_pd(const LawParams& p, const Measurement& m, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  out.tau_rest += m.G_j;
  out.v.setZero();
  out.tau_pss.setZero();
  out.tau = out.tau_rest;
}

/// (2): τ = K_P e - K_D q̇ + G_j + v (u_bᵀG_b).  Regulation (q̇_d unused).
/// Claim: passive, (7): ΔQ <= W_c; closure ΔQ + D_j - W_c - Π = 0.
void law_eq2(const LawParams& p, const Measurement& m, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  out.tau_rest += m.G_j;
  applyPss(p.pss, m.ubG(), m, out);
}

/// (8): τ = K_P e - K_D q̇ + G_j - h_j + v (u_bᵀG_b - u_bᵀh_b).  Regulation.
/// Claim: V' = -q̇ᵀK_D q̇, (9); closure ΔQ + D_j - Π = 0.
void law_eq8(const LawParams& p, const Measurement& m, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  out.tau_rest += m.G_j - m.h_j;
  applyPss(p.pss, m.ubG() - m.ubh(), m, out);
}

/// (10): τ = K_P e - K_D q̇ + G_j - h_j + v (u_bᵀG_b - u_bᵀh_b - a_f - a_j).  Regulation.
/// Claim: V' = -q̇ᵀK_D q̇ - a_f - a_j, GAS (11); closure ΔQ + D_j + A_f + A_j - Π = 0.
void law_eq10(const LawParams& p, const Measurement& m, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  out.tau_rest += m.G_j - m.h_j;
  out.a_f = a_f(p.gains, m);
  out.a_j = a_j(p.gains, out);
  applyPss(p.pss, m.ubG() - m.ubh() - out.a_f - out.a_j, m, out);
}

/// (12): τ = K_P e - K_D q̇ + G_j + v (u_bᵀG_b - q̇_dᵀK_P e).  Tracking.
/// Claim: passive, (7): ΔQ <= W_c; closure ΔQ + D_j - W_c - Π = 0.
void law_eq12(const LawParams& p, const Measurement& m, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  out.tau_rest += m.G_j;
  applyPss(p.pss, m.ubG() - qdotdKe(p.gains, m, 1.0, out), m, out);
}

/// (15): τ = K_P e - K_D q̇ + G_j - h_j
///           + v (u_bᵀG_b - u_bᵀh_b - q̇_dᵀK_P e - a_f - a_j).  Tracking.
/// Claim: V' = -q̇ᵀK_D q̇ - a_f - a_j, GAS (11); closure ΔQ + D_j + A_f + A_j - Π = 0.
void law_eq15(const LawParams& p, const Measurement& m, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  out.tau_rest += m.G_j - m.h_j;
  out.a_f = a_f(p.gains, m);
  out.a_j = a_j(p.gains, out);
  applyPss(p.pss, m.ubG() - m.ubh() - qdotdKe(p.gains, m, 1.0, out) - out.a_f - out.a_j, m, out);
}

/// (22): τ = K_P e - K_D q̇ + v (m g ż_c).  Model-free regulation.
/// Claim: passive, (24): ΔQ <= W_c - W_rot; closure ΔQ + D_j - W_c - Π = 0.
void law_eq22(const LawParams& p, const Measurement& m, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  applyPss(p.pss, m.mgzdot(), m, out);
}

/// (25): τ = K_P e - K_D q̇ + v (v_c·f_g + m g ż_c).  Model-free regulation.
/// Claim: passive, (26): ΔQ <= W_rel - W_rot; closure ΔQ + D_j - W_rel - Π = 0.
void law_eq25(const LawParams& p, const Measurement& m, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  applyPss(p.pss, vcfg_mgzdot(m), m, out);
}

/// (27): τ = K_P e - K_D q̇ + J_cᵀf_g + v (v_c·f_g + m g ż_c - q̇_dᵀK_P e - a_c).
/// Model-free tracking.  Claim: V' = -q̇ᵀK_D q̇ - a_c, GAS (30); in the full floating
/// base closure ΔQ + D_j + A_c - W_rot - Π = 0.
void law_eq27(const LawParams& p, const Measurement& m, Evaluation& out) {
  jointPd(p.gains, m, 1.0, out);
  out.tau_rest += m.JcT_fg;
  out.a_c = a_c(p.gains, m);
  applyPss(p.pss, vcfg_mgzdot(m) - qdotdKe(p.gains, m, 1.0, out) - out.a_c, m, out);
}

/// (36), as docs/theory.md section 4 specifies it: K_P = κ K_P,nom,
///   τ = K_P e - K_D q̇ + J_cᵀf_g + v (f_v - p_s),
///   f_v = v_c·f_g + m g ż_c - q̇_dᵀK_P e - a_c - a_j,
///   S = budget/max_i|v_i|, σ = clamp(f_v, -S, S), p_s = f_v - σ,
///   κ̇ from p_s (Law36Params), U' = ½κ̇ eᵀK_P,nom e - p_s.
/// Claim: V' = -q̇ᵀK_D q̇ - a_c - a_j - p_s + ½κ̇ eᵀK_P,nom e <= 0, (37); closure
/// ΔQ + D_j + A_c + A_j - W_rot - Π - U = 0.
void law_eq36(const LawParams& p, const Measurement& m, const LawState& s, Evaluation& out) {
  const Law36Params& k = p.law36;
  const double kappa = std::clamp(s.kappa, k.kappa_min, 1.0);
  jointPd(p.gains, m, kappa, out);
  out.tau_rest += m.JcT_fg;
  out.a_c = a_c(p.gains, m);
  out.a_j = a_j(p.gains, out);
  out.f_v = vcfg_mgzdot(m) - qdotdKe(p.gains, m, kappa, out) - out.a_c - out.a_j;

  out.pss_active = pssVector(p.pss, m.qdot, out.v);
  double S = pssSigmaBound(p.pss.budget, out.v);  // +inf when v = 0
  for (Eigen::Index i = 0; i < k.torque_limits.size(); ++i)
    if (out.v[i] != 0)
      S = std::min(S, std::max(0.0, k.torque_limits[i] - std::abs(out.tau_rest[i])) /
                          std::abs(out.v[i]));
  const double sigma = std::clamp(out.f_v, -S, S);
  out.p_s = out.f_v - sigma;  // exactly 0 when the clamp does not bind
  out.sigma = out.sigma_applied = sigma;
  out.tau_pss = sigma * out.v;
  out.tau = out.tau_rest + out.tau_pss;
  out.pss_power = m.qdot.dot(out.tau_pss);

  // Variable impedance: κ̇ = 2 p_s/(eᵀK_P,nom e) pays for p_s exactly, within the bounds.
  const double E = out.e.cwiseAbs2().dot(p.gains.K_P);  // eᵀK_P,nom e
  double kappa_dot = 0;
  if (E > 0) {
    const double pay = 2.0 * out.p_s / E;
    if (out.p_s < 0 && kappa > k.kappa_min)
      kappa_dot = std::max(pay, -k.kappa_rate_max);
    else if (out.p_s > 0 && kappa < 1.0)
      kappa_dot = std::min(pay, k.kappa_rise_max);
  }
  out.kappa_dot = kappa_dot;
  // U' = ½ (d/dt of the κ in K_P) eᵀK_P,nom e - p_s.  Inside [κ_min, 1] that κ moves at κ̇.
  // A state that an integrator step carried outside the range is read clamped, so K_P is
  // frozen until the state returns (κ̇ above never pushes it further out): no stiffness
  // change pays anything meanwhile, and U' = -p_s keeps the ledger's closure exact.
  const bool inside = s.kappa >= k.kappa_min && s.kappa <= 1.0;
  out.U_rate = 0.5 * (inside ? kappa_dot : 0.0) * E - out.p_s;
}

void ensureSized(int n, Evaluation& out) {
  if (out.e.size() != n || out.tau.size() != n || out.tau_rest.size() != n ||
      out.tau_pss.size() != n || out.v.size() != n)
    out = Evaluation(n);  // allocates once, on the first call with an unsized record
}

}  // namespace

void evaluate(const LawParams& p, const Measurement& m, const LawState& s, Evaluation& out) {
  ensureSized(m.jointCount(), out);
  switch (p.id) {
    case LawId::pd: law_pd(p, m, out); return;
    case LawId::eq2: law_eq2(p, m, out); return;
    case LawId::eq8: law_eq8(p, m, out); return;
    case LawId::eq10: law_eq10(p, m, out); return;
    case LawId::eq12: law_eq12(p, m, out); return;
    case LawId::eq15: law_eq15(p, m, out); return;
    case LawId::eq22: law_eq22(p, m, out); return;
    case LawId::eq25: law_eq25(p, m, out); return;
    case LawId::eq27: law_eq27(p, m, out); return;
    case LawId::eq36: law_eq36(p, m, s, out); return;
  }
  lawEntry(p.id).evaluate(p, m, s, out);  // a registered law, or std::invalid_argument
}

}  // namespace walker::control
