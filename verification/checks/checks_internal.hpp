// What the files of the checks (checks.hpp) share; not installed, not an API.
//
// The checks are one job a file:
//   checks.cpp      the checks of docs/theory.md section 5, one function each
//   check_table.cpp the check table (kChecks and the registered checks), their policies,
//                   the results' members and runChecks
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string>

#include <walker/verification/checks/checks.hpp>

namespace walker::verify::detail {

inline double supplyOf(control::Supply s, const host::Ledger& l) {
  switch (s) {
    case control::Supply::W_c: return l.W_c;
    case control::Supply::W_rel: return l.W_rel;
    case control::Supply::none: return 0;
  }
  return 0;
}

// Ledger differences since the first sample (the ledger starts at zero, but a trial may
// start from a State that carries earlier integrals).
inline host::Ledger since(const sim::Sample& s0, const sim::Sample& s) {
  return host::difference(s0.ledger, s.ledger);
}

inline double maxAbs(std::initializer_list<double> xs) {
  double m = 0;
  for (double x : xs) m = std::max(m, std::abs(x));
  return m;
}

/// A balance's estimate over one output interval (fixed steps with step doubling): its
/// change by the 2h - h differences summed with their signs, as its residual sums the
/// local errors of those intervals.
template <typename Balance>
double estimate(const sim::Sample& s, const Balance& balance) {
  return std::abs(balance(sim::stepErrorSample(s)));
}

inline std::string at(double t) {
  char buf[48];
  std::snprintf(buf, sizeof buf, " at t = %.4g s", t);
  return buf;
}

// The checks, one function each (checks.cpp); their rows are kChecks (check_table.cpp).
CheckResult checkPhysics(const CheckContext& x, const TrialChecks& so_far);
CheckResult checkClosure(const CheckContext& x, const TrialChecks& so_far);
CheckResult checkClaims(const CheckContext& x, const TrialChecks& so_far);
CheckResult checkMeasurement(const CheckContext& x, const TrialChecks& so_far);
CheckResult checkReplay(const CheckContext& x, const TrialChecks& so_far);
CheckResult checkPss(const CheckContext& x, const TrialChecks& so_far);
CheckResult checkPiCauses(const CheckContext& x, const TrialChecks& so_far);
CheckResult checkRates(const CheckContext& x, const TrialChecks& so_far);
CheckResult checkLaw36(const CheckContext& x, const TrialChecks& so_far);
CheckResult checkPlausible(const CheckContext& x, const TrialChecks& so_far);
CheckResult checkPassivityLiteral(const CheckContext& x, const TrialChecks& so_far);
CheckResult checkLyapunovLiteral(const CheckContext& x, const TrialChecks& so_far);
CheckResult checkPassivityAccounted(const CheckContext& x, const TrialChecks& so_far);
CheckResult checkLyapunovAccounted(const CheckContext& x, const TrialChecks& so_far);
CheckResult checkGas(const CheckContext& x, const TrialChecks& so_far);
CheckResult checkExpectation(const CheckContext& x, const TrialChecks& so_far);

}  // namespace walker::verify::detail
