#include <walker/verification/report/junit.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>

namespace walker::verify {

namespace {

std::string escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // XML 1.0 allows no control characters but tab, newline and carriage return.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r')
          out += ' ';
        else
          out += c;
    }
  }
  return out;
}

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

/// The largest positive ledger term of a literal failure.
std::string explainedBy(const TrialRow& r) {
  const Explain& x = r.explain;
  const std::pair<const char*, double> terms[] = {{"Pi_hold", x.Pi_hold},     {"Pi_eps", x.Pi_eps},
                                                  {"Pi_budget", x.Pi_budget}, {"Pi_flight", x.Pi_flight},
                                                  {"Pi_partial", x.Pi_partial},
                                                  {"W_rot", x.W_rot},         {"U_plus", x.U_plus}};
  const char* best = nullptr;
  double v = 0;
  for (const auto& [name, value] : terms)
    if (std::isfinite(value) && value > v) best = name, v = value;
  return best ? std::string(best) + " = " + num(v) + " J" : "no positive ledger term";
}

}  // namespace

std::string junitXml(const std::vector<TrialRow>& rows) {
  std::ostringstream cases;
  long tests = 0, failures = 0, errors = 0;
  for (const TrialRow& r : rows) {
    const std::string cls = "walker." + r.law + "." + enumToString(r.study) + "." + r.family;
    const std::string trial = "job " + std::to_string(r.job) + " trial " + std::to_string(r.trial) +
                              " seed " + std::to_string(r.seed);
    if (!r.ok && r.checks.empty()) {
      ++tests, ++errors;
      cases << "  <testcase classname=\"" << escaped(cls) << "\" name=\"" << escaped(trial)
            << ": run\"><error message=\"" << escaped(r.error) << "\"/></testcase>\n";
      continue;
    }
    for (CheckId id : r.checks.ids()) {
      const std::string& name = checkInfo(id).name;
      const CheckResult& c = *r.findCheck(id);
      ++tests;
      cases << "  <testcase classname=\"" << escaped(cls) << "\" name=\"" << escaped(trial + ": " + name)
            << "\">";
      const bool literal = id == CheckId::passivity_literal || id == CheckId::lyapunov_literal;
      std::string what = "margin " + num(c.margin) + " (worst " + num(c.worst) + " against " +
                         num(c.tol) + " at t = " + num(c.t_worst) + " s), seed " + std::to_string(r.seed);
      if (literal) what += ", explained by " + explainedBy(r);
      if (!c.detail.empty()) what += ": " + c.detail;
      if (!c.pass && c.gating) {
        ++failures;
        cases << "<failure message=\"" << escaped(what) << "\"/>";
      } else if (!c.pass) {
        cases << "<system-out>" << escaped("finding (not gating): " + what) << "</system-out>";
      }
      cases << "</testcase>\n";
    }
    if (!r.ok) {
      ++tests, ++errors;
      cases << "  <testcase classname=\"" << escaped(cls) << "\" name=\"" << escaped(trial)
            << ": run\"><error message=\"" << escaped(r.error) << "\"/></testcase>\n";
    }
  }
  std::ostringstream out;
  const std::string suite = rows.empty() ? "walker verify" : "walker verify " + rows.front().suite;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<testsuites tests=\"" << tests << "\" failures=\"" << failures << "\" errors=\"" << errors
      << "\">\n<testsuite name=\"" << escaped(suite) << "\" tests=\"" << tests << "\" failures=\""
      << failures << "\" errors=\"" << errors << "\">\n"
      << cases.str() << "</testsuite>\n</testsuites>\n";
  return out.str();
}

}  // namespace walker::verify
