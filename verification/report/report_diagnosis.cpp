// What explains a result (report.hpp, report_internal.hpp): the terms of what each law
// claims (controller/laws.hpp), for naming those that explain a failure of its literal
// claim; the fix the numbers of a failed energy balance suggest (accuracyHint); and the
// trend of a convergence study's literal deficit (classifyTrend).
#include <walker/verification/report/report.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <walker/controller/law_table.hpp>
#include <walker/controller/laws.hpp>
#include <walker/verification/oracle/paper_claims.hpp>
#include <walker/verification/report/report_internal.hpp>

namespace walker::report {

using detail::ClaimTerms;

ClaimTerms detail::claimTerms(const std::string& law) {
  ClaimTerms t;
  control::LawId id;
  try {
    id = control::parseLawId(law);
  } catch (const std::invalid_argument&) {
    return t;
  }
  // A registered law has no claim in the paper: its own, labelled as such.
  const bool paper = control::isBuiltinLaw(id);
  const control::Claim& c = paper ? verify::paperClaim(id) : control::lawInfo(id).claim;
  t.equation = c.paper_equation;
  t.literal = control::lawInfo(id).claim.literal;
  t.accounted = control::lawInfo(id).claim.accounted;
  if (!paper) t.literal += " (declared by the user, not the paper's)";
  if (c.kind == control::Claim::Kind::passivity) {
    t.W_rot = c.literal_minus_W_rot;
    t.U_plus = false;
  } else {
    t.W_rot = c.W_rot;
    t.U_plus = c.U;
  }
  return t;
}

namespace {

/// "1e-07": a power of ten as the suites write it.
std::string powerOfTen(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0e", x);
  return buf;
}

}  // namespace

std::string accuracyHint(const std::string& check, double worst, double tol, double accuracy,
                         const std::string& study) {
  if (check != "physics" && check != "closure") return "";
  if (!(worst > tol) || !(tol > 0) || !std::isfinite(worst) || !(accuracy > 0)) return "";
  const double f = worst / tol;
  char buf[400];
  if (f > 10) {
    std::snprintf(buf, sizeof buf,
                  "%s missed its tolerance by a factor %.2g (%.3g J against %.3g J): too much "
                  "for the accuracy (%s) to explain: a law, ledger or set-up error",
                  check.c_str(), f, worst, tol, powerOfTen(accuracy).c_str());
    return buf;
  }
  // The accuracy that would have given margin: divided by f, rounded down to a power of
  // ten (at least one decade finer).
  double suggested = std::pow(10.0, std::floor(std::log10(accuracy / f) + 1e-9));
  if (suggested >= accuracy) suggested = accuracy / 10;
  const char* setting = study == "simulate" ? "walker simulate --accuracy"
                        : study == "eps"    ? "the suite's convergence \"eps_accuracy\""
                        : study == "rate" ? "the suite's convergence \"rate_accuracy\""
                        : study == "experiment"
                            ? "the experiment's run \"accuracy\""
                            : "the suite's run \"accuracy\"";
  const double percent = 100 * (f - 1);
  char by[32];
  std::snprintf(by, sizeof by, percent >= 10 ? "%.0f" : "%.2g", percent);
  std::snprintf(buf, sizeof buf,
                "%s missed its tolerance by %s %% (%.3g J against %.3g J at accuracy %s): "
                "rerun with accuracy %s (%s)",
                check.c_str(), by, worst, tol, powerOfTen(accuracy).c_str(),
                powerOfTen(suggested).c_str(), setting);
  return buf;
}

Trend classifyTrend(const std::vector<double>& deficit, double Pi_finest, double W_rot_finest,
                    bool W_rot_applies) {
  Trend t;
  if (deficit.size() < 2) {
    t.words = "undetermined: fewer than two settings ran";
    return t;
  }
  if (std::all_of(deficit.begin(), deficit.end(), [](double d) { return d == 0; })) {
    t.kind = Trend::Kind::zero;
    t.words = "is zero at every setting: the literal claim held";
    return t;
  }
  bool decreasing = true;
  for (std::size_t i = 1; i < deficit.size(); ++i)
    decreasing = decreasing && deficit[i] <= deficit[i - 1];
  if (decreasing && deficit.back() < 0.1 * deficit.front()) {
    t.kind = Trend::Kind::tends_to_zero;
    t.words = "tends to zero";
    return t;
  }
  t.kind = Trend::Kind::does_not_tend_to_zero;
  const bool rot = W_rot_applies && W_rot_finest > Pi_finest;
  t.dominant = rot ? "W_rot" : "Pi";
  char buf[160];
  std::snprintf(buf, sizeof buf, " (at the finest setting W_rot = %.3g J, \xCE\xA0 = %.3g J)",
                W_rot_finest, Pi_finest);
  t.words = std::string("does not tend to zero: dominated by ") + (rot ? "W_rot" : "\xCE\xA0") +
            (W_rot_applies ? buf : "");
  if (!W_rot_applies) {
    std::snprintf(buf, sizeof buf, " (\xCE\xA0 = %.3g J at the finest setting)", Pi_finest);
    t.words += buf;
  }
  return t;
}

}  // namespace walker::report
