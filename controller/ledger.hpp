// The energy ledger of SPEC.md section 5: the integrals the Simbody host carries in the
// State, and the instantaneous powers they integrate.  Plain data, no Simbody.
#pragma once

namespace walker::host {

/// The energy ledger: integrals carried in the State (SPEC.md section 5).
struct Ledger {
  double W_act = 0;   ///< ∫ q̇_jᵀτ_applied
  double W_c = 0;     ///< ∫ Σ F_i·v_i (+ contact moments · ω)
  double W_rel = 0;   ///< ∫ Σ F_i·(v_i - v_c)
  double W_rot = 0;   ///< ∫ ω_b · Σ (p_i - p_c) × F_i
  double D_j = 0;     ///< ∫ q̇ᵀK_D q̇
  double Pi = 0;      ///< ∫ q̇ᵀτ_applied - (q̇ᵀτ_rest + σ)
  // Π = Π_eps + Π_budget + Π_hold, the three causes of a shortfall:
  double Pi_eps = 0;     ///< ∫ σ (q̇ᵀv - 1): dead band / ε regularisation
  double Pi_budget = 0;  ///< ∫ (σ_applied - σ) q̇ᵀv: the PSS budget clamp
  double Pi_hold = 0;    ///< ∫ q̇ᵀ(τ_applied - τ): zero-order hold and torque limits
  double Pi_flight = 0;  ///< ∫ Π while no foot touches the ground
  double A_f = 0, A_j = 0, A_c = 0;  ///< ∫ a_f, a_j, a_c
  double U = 0;       ///< ∫ ½κ̇ eᵀK_P,nom e - p_s
  double U_plus = 0;  ///< ∫ max(0, ½κ̇ eᵀK_P,nom e - p_s)
  static constexpr int kSize = 15;
};

/// Instantaneous powers at a State [W].
struct Powers {
  double P_act = 0, P_c = 0, P_rel = 0, P_rot = 0, P_pi = 0;
  double P_pi_eps = 0, P_pi_budget = 0, P_pi_hold = 0;  ///< P_pi's three parts
};

}  // namespace walker::host
