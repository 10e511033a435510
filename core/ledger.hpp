// The energy ledger (docs/theory.md section 5): the integrals the Simbody host carries in
// the State, and one table of them that every reader iterates over (the host's State
// slots, the checks, the CSV writer, the trial rows and the report), so that a term is
// added or renamed in one place.  Plain data, no Simbody.
#pragma once

#include <array>
#include <cstddef>

namespace walker::host {

/// The energy ledger: integrals carried in the State [J].
struct Ledger {
  double W_act = 0;   ///< ∫ q̇_jᵀτ_applied
  double W_c = 0;     ///< ∫ Σ F_i·v_i
  double W_stop = 0;  ///< ∫ q̇_jᵀτ_stop, the joints' mechanical stops
  double W_body = 0;  ///< ∫ Σ (M·ω + F·v_p), the ground's contact on bodies other than feet
  double W_rel = 0;   ///< ∫ Σ F_i·(v_i - v_c)
  double W_rot = 0;   ///< ∫ ω_b · Σ (p_i - p_c) × F_i
  double D_j = 0;     ///< ∫ q̇ᵀK_D q̇
  double Pi = 0;      ///< ∫ q̇ᵀτ_applied - (q̇ᵀτ_rest + σ)
  // Π = Π_eps + Π_budget + Π_hold, the three causes of a shortfall:
  double Pi_eps = 0;     ///< ∫ σ (q̇ᵀv - 1): dead band / ε regularisation
  double Pi_budget = 0;  ///< ∫ (σ_applied - σ) q̇ᵀv: the PSS budget clamp
  double Pi_hold = 0;    ///< ∫ q̇ᵀ(τ_applied - τ): zero-order hold and torque limits
  // Π by support state: Π = Π_full + Π_partial + Π_flight, Π_full while every foot
  // touches the ground.
  double Pi_flight = 0;   ///< ∫ Π while no foot touches the ground
  double Pi_partial = 0;  ///< ∫ Π while some feet touch the ground and some do not
  double A_f = 0, A_j = 0, A_c = 0;  ///< ∫ a_f, a_j, a_c
  double U = 0;       ///< ∫ ½κ̇ eᵀK_P,nom e - p_s
  double U_plus = 0;  ///< ∫ max(0, ½κ̇ eᵀK_P,nom e - p_s)
  // Each cause's part where that cause is absent; zero for a correct law (section 5,
  // "Π by cause").  The host decides presence itself, from q̇, ε, σ and the budget, not
  // from what the law reports about itself.
  double Pi_eps_active = 0;        ///< ∫ σ (q̇ᵀv - 1) while the PSS is active
  double Pi_budget_unclamped = 0;  ///< ∫ (σ_applied - σ) q̇ᵀv while |σ| is within the budget
  double U_plus_unexcused = 0;     ///< ∫ max(0, U') while κ could still have paid
  /// ∫ max(0, Q̇ - s): every instant at which the storage Q = KE + ½eᵀK_P e rose faster
  /// than the law's literal claim allows, s its supply rate (P_c for (7), P_c - P_rot for
  /// (24), P_rel - P_rot for (26)) or 0 for the Lyapunov claims (V̇ ≤ 0): the literal
  /// deficit, which no later dissipation nets out
  double Q_excess = 0;

  /// The external supplies outside every law's balance: the joints' stops and the ground's
  /// contact on bodies that carry no foot (both the robot's, not the law's).
  double W_ext() const { return W_stop + W_body; }
};

/// One ledger term: its name (the CSV column, the trial row's key), where it lives in a
/// Ledger, and what it integrates.
struct LedgerTerm {
  const char* name;
  double Ledger::*member;
  const char* integrand;
};

inline constexpr std::array<LedgerTerm, 22> kLedgerTerms = {{
    {"W_act", &Ledger::W_act, "q̇ᵀτ_applied, power of the actuators"},
    {"W_c", &Ledger::W_c, "Σ F_i·v_i, power of the contact forces on the robot"},
    {"W_stop", &Ledger::W_stop, "q̇ᵀτ_stop, power of the joints' mechanical stops"},
    {"W_body", &Ledger::W_body,
     "Σ (M·ω + F·v_p), power of the ground's contact forces on the bodies that carry no foot"},
    {"W_rel", &Ledger::W_rel, "Σ F_i·(v_i - v_c), contact power relative to the CoM"},
    {"W_rot", &Ledger::W_rot, "ω_b·Σ (p_i - p_c) × F_i, the base-rotation residual"},
    {"D_j", &Ledger::D_j, "q̇ᵀK_D q̇, joint damping"},
    {"Pi", &Ledger::Pi, "q̇ᵀτ_applied - (q̇ᵀτ_rest + σ), power asked for and not delivered"},
    {"Pi_eps", &Ledger::Pi_eps, "σ (q̇ᵀv - 1), Π's part from the ε regularisation or dead band"},
    {"Pi_budget", &Ledger::Pi_budget, "(σ_applied - σ) q̇ᵀv, Π's part from the PSS budget"},
    {"Pi_hold", &Ledger::Pi_hold, "q̇ᵀ(τ_applied - τ), Π's part from the hold and the limits"},
    {"Pi_flight", &Ledger::Pi_flight, "Π's integrand while no foot touches the ground"},
    {"Pi_partial", &Ledger::Pi_partial,
     "Π's integrand while some feet touch the ground and some do not"},
    {"A_f", &Ledger::A_f, "a_f = u_bᵀK_F u_b"},
    {"A_j", &Ledger::A_j, "a_j = eᵀK_j e"},
    {"A_c", &Ledger::A_c, "a_c = v_cᵀK_c v_c"},
    {"U", &Ledger::U, "½κ̇ eᵀK_P,nom e - p_s, net energy of (36)'s feasibility mechanism"},
    {"U_plus", &Ledger::U_plus, "max(0, U'), energy stiffness modulation did not pay for"},
    {"Pi_eps_active", &Ledger::Pi_eps_active, "Π_eps's integrand while the PSS is active"},
    {"Pi_budget_unclamped", &Ledger::Pi_budget_unclamped,
     "Π_budget's integrand while |σ| is within the budget"},
    {"U_plus_unexcused", &Ledger::U_plus_unexcused,
     "max(0, U') while κ was above κ_min and free to fall at the paying rate"},
    {"Q_excess", &Ledger::Q_excess,
     "max(0, Q̇ - s), Q̇ = P_act + P_c - m g ż_c + ėᵀK_P e + ½κ̇ eᵀK_P,nom e, s the literal "
     "claim's supply rate (0 for V̇ ≤ 0): where the literal claim fails"},
}};

inline constexpr std::size_t kLedgerSize = kLedgerTerms.size();

/// l_b - l_a, term by term.
inline Ledger difference(const Ledger& a, const Ledger& b) {
  Ledger d;
  for (const LedgerTerm& t : kLedgerTerms) d.*t.member = b.*t.member - a.*t.member;
  return d;
}

/// Instantaneous powers at a State [W].
struct Powers {
  double P_act = 0, P_c = 0, P_rel = 0, P_rot = 0, P_pi = 0, P_stop = 0;
  double P_body = 0;  ///< the ground's contact on the bodies that carry no foot
  double P_pi_eps = 0, P_pi_budget = 0, P_pi_hold = 0;  ///< P_pi's three parts
};

}  // namespace walker::host
