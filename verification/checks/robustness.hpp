// Robustness: one signed number per claim per trial (docs/theory.md section 5.6), positive
// when the claim held with margin and negative when it failed, so that a search can
// minimise it over the initial states (verification/runner/falsify.hpp).  The literal and
// accounted claims' robustness is their check's margin, min_t (tol - violation)/tol (the
// literal deficit against the check's tolerance, in units of it); GAS's is the least of
// the final |e|∞ against its bound, the final |u| against its bound (regulation laws) and
// V's decay over the trial, 1 - V(T)/V(0).  Pure: no Simbody.
#pragma once

#include <limits>

#include <walker/verification/checks/checks.hpp>

namespace walker::verify {

struct Robustness {
  double literal = std::numeric_limits<double>::quiet_NaN();    ///< NaN: no literal claim
  double accounted = std::numeric_limits<double>::quiet_NaN();  ///< NaN: no accounted claim
  double gas = std::numeric_limits<double>::quiet_NaN();        ///< NaN: no GAS claim
};

/// The GAS robustness: min((e_tol - e_end)/e_tol, (u_tol - u_end)/u_tol unless tracking,
/// 1 - V_T/V_0 when V_0 > 0).  Negative whenever the trial did not converge (e_end >=
/// e_tol, or |u| >= u_tol for a regulation law) and also when V ended above where it
/// started; a NaN input gives -infinity (as a NaN violation gives a check's worst margin).
double gasRobustness(double e_end, double e_tol, double u_end, double u_tol, bool tracking,
                     double V0, double VT);

/// The trial's robustness from its checks (the literal and accounted checks that ran) and,
/// when GAS was analysed, the final state: |e|∞ and |u| at the end, V at 0 and at the end.
Robustness robustnessOf(const TrialChecks& c, double e_tol, double u_end, double u_tol,
                        bool tracking, double V0, double VT);

}  // namespace walker::verify
