// The power-shaping signal (PSS), docs/theory.md section 3.  Allocation-free, any n.
#include <walker/controller/pss.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace walker::control {

namespace {

/// Paper form (2): A = {i : |q̇_i| > ε}, r = |A|, v_i = 1/(r q̇_i) on A, 0 elsewhere.
/// q̇ᵀv = Σ_A 1/r = 1 when r > 0; v = 0 (and q̇ᵀv = 0) when r = 0.
bool pssPaper(double eps, const Eigen::Ref<const Eigen::VectorXd>& qdot,
              Eigen::Ref<Eigen::VectorXd> v) {
  const Eigen::Index n = qdot.size();
  Eigen::Index r = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (std::abs(qdot[i]) > eps) ++r;
  if (r == 0) {
    v.setZero();
    return false;
  }
  const double rd = static_cast<double>(r);
  for (Eigen::Index i = 0; i < n; ++i)
    v[i] = std::abs(qdot[i]) > eps ? 1.0 / (rd * qdot[i]) : 0.0;
  return true;
}

/// Minimum-norm form: v = q̇/|q̇|² when |q̇| > ε (compared as |q̇|² > ε²), else 0.
/// q̇ᵀv = 1 when active; |v| = 1/|q̇|, the smallest |v| with q̇ᵀv = 1.
bool pssMinNorm(double eps, const Eigen::Ref<const Eigen::VectorXd>& qdot,
                Eigen::Ref<Eigen::VectorXd> v) {
  const double n2 = qdot.squaredNorm();
  if (!(n2 > eps * eps) || n2 == 0.0) {  // n2 == 0 only matters if eps is not > 0
    v.setZero();
    return false;
  }
  v = qdot / n2;
  return true;
}

/// Regularized form: v = q̇/max(|q̇|², ε²).  q̇ᵀv = 1 when |q̇|² >= ε² (active), and
/// |q̇|²/ε² below; |v| <= 1/ε; q̇ = 0 gives v = 0.
bool pssRegularized(double eps, const Eigen::Ref<const Eigen::VectorXd>& qdot,
                    Eigen::Ref<Eigen::VectorXd> v) {
  const double n2 = qdot.squaredNorm();
  const double eps2 = eps * eps;
  const double den = n2 >= eps2 ? n2 : eps2;
  if (den == 0.0) {  // q̇ = 0 with eps = 0 (invalid parameters): no 0/0
    v.setZero();
    return false;
  }
  v = qdot / den;
  return n2 >= eps2;
}

}  // namespace

bool pssVector(const PssParams& p, const Eigen::Ref<const Eigen::VectorXd>& qdot,
               Eigen::Ref<Eigen::VectorXd> v) {
  switch (p.form) {
    case PssForm::paper: return pssPaper(p.eps, qdot, v);
    case PssForm::min_norm: return pssMinNorm(p.eps, qdot, v);
    case PssForm::regularized: return pssRegularized(p.eps, qdot, v);
  }
  v.setZero();
  return false;
}

double pssSigmaBound(double budget, const Eigen::Ref<const Eigen::VectorXd>& v) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (!(budget > 0) || v.size() == 0) return inf;
  const double vmax = v.cwiseAbs().maxCoeff();
  if (!(vmax > 0)) return inf;  // v = 0: nothing is injected whatever σ is
  // S = budget / max_i |v_i|, rounded down until S·max_i|v_i| <= budget holds in floating
  // point too, so that |v_i σ| <= budget for every joint exactly (rounding is monotone,
  // so the largest |v_i| gives the largest product).  The quotient is correctly rounded,
  // so its product with vmax is within two ulps of the budget and two or three steps down
  // reach it; the loop is bounded all the same (a law's evaluation must always end), and
  // should the bound not be met it returns 0, which injects nothing.
  constexpr int kMaxSteps = 16;
  double S = budget / vmax;
  for (int i = 0; i < kMaxSteps && S > 0 && S * vmax > budget; ++i) S = std::nextafter(S, 0.0);
  return S * vmax <= budget ? S : 0.0;
}

}  // namespace walker::control
