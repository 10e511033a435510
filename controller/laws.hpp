// The paper's control laws (2), (8), (10), (12), (15), (22), (25), (27), (36) and the
// joint PD law with gravity compensation, as pure allocation-free functions of a
// Measurement (docs/theory.md section 4).
//
// Common part: τ = K_P e - K_D q̇_j + (law terms) + v σ, with e = q_d - q_j,
// a_f = u_bᵀK_F u_b, a_j = eᵀK_j e, a_c = v_cᵀK_c v_c.
//
// | id   | extra joint terms | σ                                               |
// | pd   | +G_j              | (no PSS)                                        |
// | eq2  | +G_j              | u_bᵀG_b                                         |
// | eq8  | +G_j - h_j        | u_bᵀG_b - u_bᵀh_b                               |
// | eq10 | +G_j - h_j        | u_bᵀG_b - u_bᵀh_b - a_f - a_j                   |
// | eq12 | +G_j              | u_bᵀG_b - q̇_dᵀK_P e                             |
// | eq15 | +G_j - h_j        | u_bᵀG_b - u_bᵀh_b - q̇_dᵀK_P e - a_f - a_j       |
// | eq22 | none              | m g ż_c                                         |
// | eq25 | none              | v_c·f_g + m g ż_c                               |
// | eq27 | +J_cᵀf_g          | v_c·f_g + m g ż_c - q̇_dᵀK_P e - a_c             |
// | eq36 | +J_cᵀf_g          | f_v - p_s, f_v = (27)'s σ - a_j, with budget S, |
// |      |                   | σ = clamp(f_v, -S, S), p_s = f_v - σ,           |
// |      |                   | K_P = κ K_P,nom, κ̇ from p_s (see Law36Params)   |
//
// Every evaluation also returns τ_rest (the law without its PSS term), τ_pss, v, σ,
// whether the PSS was active, and the law's own terms; every law declares its claim
// (storage, supply, closure terms, literal claim) so that the verification reads
// them instead of re-deriving them.
//
// Each law is one file, controller/laws/<name>.cpp (controller/laws/law_file.hpp), named
// once in controller/laws/list.hpp.  A program may add laws of its own at run time
// (controller/law_table.hpp): they get ids past the built-in ones, and toString, parseLawId,
// lawInfo, validate and evaluate know them.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>

#include <walker/controller/measurement.hpp>
#include <walker/controller/pss.hpp>

namespace walker::control {

/// The built-in laws, from controller/laws/list.hpp.  An id past the last is a law registered
/// at run time (registerLaw in controller/law_table.hpp; isBuiltinLaw tells them apart).
enum class LawId {
#define WALKER_LAW(name, equation) name,
#include <walker/controller/laws/list.hpp>
#undef WALKER_LAW
};

/// How many built-in laws there are, and how many of them are the paper's (equation != 0).
constexpr std::size_t kBuiltinLawCount = 0
#define WALKER_LAW(name, equation) +1
#include <walker/controller/laws/list.hpp>
#undef WALKER_LAW
    ;
constexpr std::size_t kPaperLawCount = 0
#define WALKER_LAW(name, equation) +((equation) != 0 ? 1 : 0)
#include <walker/controller/laws/list.hpp>
#undef WALKER_LAW
    ;

/// The built-in law ids, in the list's order (the paper's, pd first).
const std::array<LawId, kBuiltinLawCount>& allLaws();
/// The laws of the paper (the built-in ones with an equation: all but pd).
const std::array<LawId, kPaperLawCount>& paperLaws();
/// "pd", "eq2", ..., "eq36", or a registered law's name ("?" for an unknown id)
const char* toString(LawId id);
/// Parses the names above and the registered laws' names; throws std::invalid_argument
/// naming the value and every known name.
LawId parseLawId(const std::string& s);

/// Which work integral a law's balance is supplied by.
enum class Supply { none, W_c, W_rel };
constexpr EnumNames<Supply, 3> enumNames(Supply) {
  return {"supply", {{{Supply::none, "none"}, {Supply::W_c, "W_c"}, {Supply::W_rel, "W_rel"}}}};
}
inline const char* toString(Supply s) { return enumToString(s); }

/// What a law claims and how its energy closes (docs/theory.md section 5).  With
/// Q = KE + ½ eᵀK_P e the closure residual is
///   ΔQ + D_j + [A_f] + [A_j] + [A_c] - supply - [W_rot] - Π - [U]
/// where bracketed terms appear when the flag is set.  The literal claim is either
/// passivity ΔQ ≤ literal_supply - [W_rot] or Lyapunov non-increase of V = Q.
struct Claim {
  enum class Kind { none, passivity, lyapunov };
  Kind kind = Kind::none;
  int paper_equation = 0;        ///< the inequality the paper states: 7, 9, 11, 24, 26, 30, 37
  Supply closure_supply = Supply::none;
  bool A_f = false, A_j = false, A_c = false, W_rot = false, U = false;
  Supply literal_supply = Supply::none;  ///< passivity only
  bool literal_minus_W_rot = false;      ///< (24), (26) evaluated in the full floating base
  const char* storage = "Q = KE + 1/2 e^T K_P e";
  const char* literal = "";      ///< the paper's claim as stated, e.g. "dQ <= W_c"
  const char* accounted = "";    ///< the claim with Pi, W_rot, U joining the supply
};

/// The model-based fields of the Measurement a law reads.  The host computes only these
/// (and leaves the others NaN, so that a law reading an undeclared field shows NaN);
/// q, q̇, q_d, q̇_d, m, g, v_c, u_b, f_g and the per-foot data are always measured (the
/// ledger needs them).
struct Inputs {
  bool G = false;        ///< G_b, G_j: one multiplyByM
  bool h = false;        ///< h_b, h_j: one Jacobian-transpose product
  bool JcT_fg = false;   ///< J_cᵀf_g: one Jacobian-transpose product and the CoM spread
  /// f_g in σ (always measured): declared so that the host knows the law feeds the
  /// contact forces back (host::contactFeedback).
  bool f_g = false;
};

/// The state a law integrates beyond the robot's, and what that needs (its file declares it).
struct LawStateUse {
  bool kappa = false;         ///< integrates LawState::kappa from Evaluation::kappa_dot ((36))
  bool needs_budget = false;  ///< its feasibility needs a PSS budget: validate refuses 0
};

struct LawInfo {
  LawId id = LawId::pd;
  int equation = 0;         ///< paper equation number (0 for pd and registered laws)
  bool model_free = false;  ///< reads no model quantity but the total mass
  bool tracking = false;    ///< uses q̇_d (tracking law) or assumes q_d constant (regulation)
  bool has_pss = false;
  const char* kind = "";    ///< e.g. "model-based, regulation"
  const char* sigma = "";   ///< σ as text
  const char* terms = "";   ///< extra joint terms as text
  Claim claim;
  Inputs inputs;
};
/// A built-in or registered law's description; throws std::invalid_argument for another id.
const LawInfo& lawInfo(LawId id);

/// Gains, SI units.  Diagonal matrices are stored as vectors.
struct Gains {
  Eigen::VectorXd K_P;   ///< (n) [N m/rad]; for eq36 this is K_P,nom
  Eigen::VectorXd K_D;   ///< (n) [N m s/rad]
  Eigen::VectorXd K_j;   ///< (n) [W/rad^2]
  Vector6d K_F = Vector6d::Constant(1e-3);            ///< (6) on u_b = [ω; v]
  Eigen::Vector3d K_c = Eigen::Vector3d::Constant(1e-3);  ///< (3) [W s^2/m^2]
  /// Defaults for n joints: K_P = 2, K_D = 0.05, K_j = 1e-3, K_F = K_c = 1e-3.
  static Gains defaults(int n);
};

/// Law (36)'s variable impedance: κ in [kappa_min, 1], K_P = κ K_P,nom.
///  p_s < 0 (the clamp withheld dissipation): κ̇ = 2 p_s/(eᵀK_P,nom e), bounded below
///          by -kappa_rate_max, and 0 at κ = kappa_min;
///  p_s > 0 (surplus dissipation) and κ < 1: κ̇ = min(2 p_s/(eᵀK_P,nom e), kappa_rise_max);
///  whatever is not paid is U' = ½κ̇ eᵀK_P,nom e - p_s > 0 (recorded as unpaid).
/// The state κ is read clamped to [kappa_min, 1]; while a state lies outside that range
/// (an integrator overshoot) K_P is frozen, so U' = -p_s there and κ̇ steers it back.
struct Law36Params {
  double kappa_min = 0.2;
  double kappa_rate_max = 50.0;  ///< [1/s], bound on the fall rate
  double kappa_rise_max = 1.0;   ///< [1/s], bound on the rise rate
  /// The actuators' torque limits (n) or empty.  When set, the PSS budget of joint i is
  /// also the headroom its actuator has left, max(0, limit_i - |τ_rest,i|): S becomes
  /// min(budget / max|v_i|, min_i headroom_i / |v_i|), so that τ = τ_rest + v σ is a
  /// feasible input (the paper's s_c, (38)).  The host sets it on real actuators.
  Eigen::VectorXd torque_limits;
};

/// The names of (36)'s outputs (controller/laws/eq36.cpp, LawOutput): the columns of its own
/// in the trajectory CSV, which `walker plot` (figs. 10 and 11) and `walker animate` read.
namespace law36_output {
inline constexpr const char* kappa = "kappa";  ///< the stiffness state κ, as integrated [1]
inline constexpr const char* f_v = "f_v";      ///< the power (36) asks the PSS for [W]
inline constexpr const char* p_s = "p_s";      ///< f_v - σ, withheld by the budget [W]
}  // namespace law36_output

struct LawParams {
  LawId id = LawId::pd;
  Gains gains;
  PssParams pss;
  Law36Params law36;
};

/// The law's own state (lives in the Simbody State when hosted).
struct LawState {
  double kappa = 1.0;    ///< (36) only
};

/// Everything one evaluation produces.  Sized once; evaluation never allocates.
struct Evaluation {
  Evaluation() = default;
  explicit Evaluation(int n);

  Eigen::VectorXd e;          ///< e = q_d - q_j (n) [rad]
  Eigen::VectorXd tau;        ///< τ = τ_rest + τ_pss (n) [N m]
  Eigen::VectorXd tau_rest;   ///< the law without its PSS term (n)
  Eigen::VectorXd tau_pss;    ///< v σ_applied (n)
  Eigen::VectorXd v;          ///< the PSS vector (n)
  double sigma = 0;           ///< σ as the law's closure counts it (the law's request;
                              ///< for eq36 f_v - p_s) [W]
  double sigma_applied = 0;   ///< σ after the budget clamp, multiplying v [W]
  double pss_power = 0;       ///< q̇ᵀτ_pss, power actually injected by the PSS [W]
  bool pss_active = false;
  double a_f = 0, a_j = 0, a_c = 0;  ///< the laws' injected dissipation [W]
  double f_v = 0, p_s = 0;    ///< (36) [W]
  double kappa = 1, kappa_dot = 0;   ///< (36) stiffness scale and its rate [1/s]
  double U_rate = 0;          ///< (36) ½κ̇ eᵀK_P,nom e - p_s [W]
  double spring_energy = 0;   ///< ½ eᵀK_P e with the current K_P [J]
  double D_rate = 0;          ///< q̇ᵀK_D q̇ [W]
};

/// Checks the id (built-in or registered), sizes (gains vs measurement) and parameter
/// sanity; throws std::invalid_argument naming the field and value.  Call once at set-up.
void validate(const LawParams& p, int n_joints);

/// Evaluates law p.id on the measurement (a registered law through its table entry).
/// Allocation-free.  Preconditions (checked by validate): sizes match.  Non-finite
/// measurement values propagate to τ; the host does not check the measurement (a hosted
/// run stops at a non-finite state: verification/simulation/simulation.cpp).
void evaluate(const LawParams& p, const Measurement& m, const LawState& s, Evaluation& out);

// Building blocks of every built-in law, for laws of your own (law_table.hpp).

/// The common part with K_P = κ K_P,nom: e = q_d - q_j, τ_rest = K_P e - K_D q̇,
/// spring_energy = ½eᵀK_P e, D_rate = q̇ᵀK_D q̇; every other scalar reset (κ = kappa).
void jointPd(const Gains& g, const Measurement& m, double kappa, Evaluation& out);
/// The PSS term for a requested power σ: v from the form's vector (pss.hpp) and whether it
/// is active, σ_applied = clamp(σ, ±pssSigmaBound(budget, v)), τ_pss = v σ_applied,
/// τ = τ_rest + τ_pss, pss_power = q̇ᵀτ_pss.  Evaluation::sigma keeps the request; the
/// budget's shortfall and q̇ᵀv ≠ 1 show up in the ledger's Π.
void applyPss(const PssParams& pss, double sigma, const Measurement& m, Evaluation& out);

}  // namespace walker::control
