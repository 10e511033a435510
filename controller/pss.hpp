// The power-shaping signal (PSS), docs/theory.md section 3.
//
// A PSS term is τ_pss = v σ: a vector v with q̇_jᵀv = 1 injects exactly the scalar
// power σ.  Three forms of v are offered:
//  - paper (2):     A = {i : |q̇_i| > ε}, r = |A|, v_i = 1/(r q̇_i) on A, else 0;
//  - min-norm:      v = q̇/|q̇|² when |q̇| > ε, else 0 (smallest |v| with q̇ᵀv = 1);
//  - regularized:   v = q̇/max(|q̇|², ε²) (continuous; q̇ᵀv = |q̇|²/ε² below ε).
// An optional per-joint budget bounds |τ_pss,i| by clamping σ to ±budget/max_i|v_i|.
// All functions are allocation-free and work for any n.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>

#include <walker/core/enum_names.hpp>

namespace walker::control {

enum class PssForm { paper, min_norm, regularized };
constexpr EnumNames<PssForm, 3> enumNames(PssForm) {
  return {"PSS form",
          {{{PssForm::paper, "paper"},
            {PssForm::min_norm, "min-norm"},
            {PssForm::regularized, "regularized"}}}};
}

/// "paper", "min-norm", "regularized"
inline const char* toString(PssForm f) { return enumToString(f); }
/// Parses the names above; throws std::invalid_argument naming the value otherwise.
inline PssForm parsePssForm(const std::string& s) { return enumParse<PssForm>(s); }
/// True for the forms with a dead band (paper, min-norm): they switch discontinuously.
inline bool hasDeadBand(PssForm f) { return f != PssForm::regularized; }

struct PssParams {
  PssForm form = PssForm::regularized;
  double eps = 1e-2;     ///< ε, threshold on the joint rates [rad/s], > 0
  double budget = 0;     ///< τ_pss,max per joint [N m]; 0 = no budget
};

/// Computes v for the joint rates q̇ (both of size n).  Returns whether the PSS is
/// active: r > 0 (paper), |q̇| > ε (min-norm), |q̇| >= ε (regularized).  q̇ = 0 gives
/// v = 0 without dividing by zero.
bool pssVector(const PssParams& p, const Eigen::Ref<const Eigen::VectorXd>& qdot,
               Eigen::Ref<Eigen::VectorXd> v);

/// Whether the PSS is active, decided from q̇ and ε alone (the form's own rule,
/// docs/theory.md section 3), not from what the law reports: the paper form when some
/// |q̇_i| > ε, min-norm when |q̇| > ε, regularized when |q̇| >= ε.  The host integrates Π_ε
/// where it is active, the checks test the PSS identity there: both ask this.
inline bool pssActive(const PssParams& p, const Eigen::Ref<const Eigen::VectorXd>& qdot) {
  switch (p.form) {
    case PssForm::paper:  // a plain loop: no Eigen array comparison, whose instantiation
                          // trips over Simbody's generic operator!= in a user's file
      for (Eigen::Index i = 0; i < qdot.size(); ++i)
        if (std::abs(qdot[i]) > p.eps) return true;
      return false;
    case PssForm::min_norm: return qdot.squaredNorm() > p.eps * p.eps;
    case PssForm::regularized: return qdot.squaredNorm() >= p.eps * p.eps;
  }
  return false;
}

/// The largest |σ| the budget allows for this v: budget / max_i |v_i|; +inf when the
/// budget is off or v = 0.
double pssSigmaBound(double budget, const Eigen::Ref<const Eigen::VectorXd>& v);

}  // namespace walker::control
