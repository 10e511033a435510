#include <walker/verification/checks/robustness.hpp>

#include <algorithm>
#include <cmath>

namespace walker::verify {

double gasRobustness(double e_end, double e_tol, double u_end, double u_tol, bool tracking,
                     double V0, double VT) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double rho_e = (e_tol - e_end) / e_tol;
  const double rho_u = tracking ? inf : (u_tol - u_end) / u_tol;
  const double rho_V = V0 > 0 ? 1 - VT / V0 : inf;
  if (std::isnan(rho_e) || std::isnan(rho_u) || std::isnan(rho_V) || std::isnan(V0)) return -inf;
  return std::min({rho_e, rho_u, rho_V});
}

Robustness robustnessOf(const TrialChecks& c, double e_tol, double u_end, double u_tol,
                        bool tracking, double V0, double VT) {
  Robustness r;
  const CheckResult& lit = c.passivity_literal.ran ? c.passivity_literal : c.lyapunov_literal;
  const CheckResult& acc = c.passivity_accounted.ran ? c.passivity_accounted : c.lyapunov_accounted;
  if (lit.ran) r.literal = lit.margin;
  if (acc.ran) r.accounted = acc.margin;
  if (c.gas.ran) r.gas = gasRobustness(c.gas.e_inf_end, e_tol, u_end, u_tol, tracking, V0, VT);
  return r;
}

}  // namespace walker::verify
