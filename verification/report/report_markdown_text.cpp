// report.md's text (report_internal.hpp): numbers with their units, a configuration and the
// cells the sections share, Markdown escaping and table rows.
#include <walker/verification/report/report.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <walker/verification/checks/checks.hpp>
#include <walker/verification/report/report_internal.hpp>

namespace walker::report {

using detail::jsonNumber;
using detail::kEps;

std::string detail::fmt(double v) {
  if (std::isnan(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string detail::fmt(const Json& v) {
  if (v.is_number_integer()) return v.dump();
  return fmt(jsonNumber(v));
}

std::string detail::joules(const Json& v) { return fmt(v) + " J"; }

std::string detail::hertz(const Json& v) {
  const double x = jsonNumber(v);
  if (std::isnan(x)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

std::string detail::percent(const Json& fraction) {
  return fraction.is_number() ? fmt(100.0 * fraction.get<double>()) + " %" : "n/a";
}

std::string detail::plain(const Json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

std::string detail::seedText(const Json& id) { return id.is_null() ? "n/a" : plain(id["seed"]); }

bool detail::mixedIntegration(const Json& summary) {
  return summary["integrator"] == "mixed" || summary["accuracy"] == "mixed";
}

std::string detail::configurationText(const Json& g, bool with_integrator) {
  std::string s = g["mode"].get<std::string>();
  if (g.contains("rate_hz") && g["rate_hz"].is_number()) s += " " + hertz(g["rate_hz"]) + " Hz";
  s += ", " + g["pss"].get<std::string>();
  if (g.contains("eps") && g["eps"].is_number())
    s += ", " + std::string(kEps) + " = " + fmt(g["eps"]);
  if (with_integrator) s += ", " + g["integrator"].get<std::string>() + " " + fmt(g["accuracy"]);
  if (g.value("tier", std::string("ideal")) == "realistic")
    s += ", realistic: GAF " + g.value("gaf", std::string("?")) + ", torque limits x" +
         fmt(g.value("torque_scale", Json(1.0)));
  return s;
}

std::string detail::gasCell(const Json& gas) {
  if (gas["run"].get<std::size_t>() == 0) return "–";
  std::string s = gas["converged"].dump() + "/" + gas["run"].dump() + " (" +
                  percent(gas["converged_fraction"]) + ")";
  if (gas["median_time"].is_number()) s += ", median " + fmt(gas["median_time"]) + " s";
  return s;
}

std::string detail::text(const std::string& c) {
  std::string s;
  for (char ch : c)
    s += ch == '|'                  ? std::string("\\|")
         : ch == '\n' || ch == '\r' ? std::string(" ")
         : ch == '<'                ? std::string("&lt;")
         : ch == '>'                ? std::string("&gt;")
         : ch == '&'                ? std::string("&amp;")
                                    : std::string(1, ch);
  return s;
}

std::string detail::code(const std::string& c) {
  std::string s;
  for (char ch : c) s += ch == '`' ? '\'' : ch == '\n' || ch == '\r' ? ' ' : ch;
  return s;
}

std::string detail::tableRow(const std::vector<std::string>& cells) {
  std::string s = "|";
  for (const auto& c : cells) s += " " + text(c) + " |";
  return s + "\n";
}

std::string detail::tableRule(std::size_t n) {
  std::string s = "|";
  for (std::size_t i = 0; i < n; ++i) s += "---|";
  return s + "\n";
}

}  // namespace walker::report
