// summary.json's stability maps (report.hpp, "Summary"): per law, the map's points and
// the trials that observed GAS at a point's gains.
#include <walker/verification/report/report.hpp>

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <walker/controller/laws.hpp>
#include <walker/verification/report/report_internal.hpp>

namespace walker::report {

using detail::linearJson;
using detail::number;

/// The stability maps: per law, its points (K_P, K_D, the dominant Re λ), and the trials
/// that observed GAS at a point's gains (main and experiment rows of the law on compliant
/// feet with those gains: the defaults, K_P 2 and K_D 0.05, or the configuration's).
Json detail::mapsSummary(const std::vector<TrialRow>& rows) {
  Json out = Json::array();
  std::map<std::string, Json> by_law;
  std::vector<std::string> order;
  for (const auto& r : rows) {
    if (r.study != verify::Study::map || !r.ok) continue;
    if (!by_law.count(r.law)) {
      by_law[r.law] = Json{{"law", r.law}, {"points", Json::array()}, {"observed", Json::array()}};
      order.push_back(r.law);
    }
    Json p = linearJson(r.linear);
    p["kp"] = number(r.kp);
    p["kd"] = number(r.kd);
    by_law[r.law]["points"].push_back(p);
  }
  for (const auto& law : order) {
    Json& m = by_law[law];
    std::map<std::pair<double, double>, std::pair<int, int>> seen;  // (kp, kd) -> run, converged
    for (const auto& r : rows) {
      if (r.law != law || !r.ok || !r.gas.ran || r.mechanics != "compliant" || r.tier != verify::Tier::ideal)
        continue;
      static const control::Gains defaults = control::Gains::defaults(1);
      const double kp = std::isfinite(r.kp) ? r.kp : defaults.K_P[0];
      const double kd = std::isfinite(r.kd) ? r.kd : defaults.K_D[0];
      auto& c = seen[{kp, kd}];
      ++c.first;
      c.second += r.gas.converged;
    }
    for (const auto& [gains, c] : seen)
      m["observed"].push_back(Json{{"kp", gains.first}, {"kd", gains.second}, {"run", c.first},
                                   {"converged", c.second}});
    out.push_back(m);
  }
  return out;
}

}  // namespace walker::report
