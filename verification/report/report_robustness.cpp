// report.md's section "Robustness": each claim's worst robustness per law, family and
// configuration over the main trials (verification/checks/robustness.hpp), read from the rows.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <walker/verification/report/report_internal.hpp>

namespace walker::report::detail {

namespace {

struct Worst {
  double value = std::nan("");
  std::uint64_t seed = 0;
  long job = -1;
  void add(double v, const TrialRow& r) {
    if (std::isnan(v)) return;
    if (std::isnan(value) || v < value) value = v, seed = r.seed, job = r.job;
  }
  std::string cell() const {
    if (std::isnan(value)) return "n/a";
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.4g (job %ld, seed %llu)", value, job,
                  static_cast<unsigned long long>(seed));
    return buf;
  }
};

struct Group {
  std::string law, family, mode;
  int trials = 0, gating_failed = 0;
  Worst literal, accounted, gas;
};

}  // namespace

std::string robustnessSection(const std::vector<TrialRow>& rows) {
  std::vector<std::string> order;
  std::map<std::string, Group> groups;
  for (const TrialRow& r : rows) {
    if (r.study != verify::Study::main || r.checks.empty()) continue;
    const std::string key = verify::rowConfiguration(r).dump();
    auto [it, fresh] = groups.try_emplace(key);
    Group& g = it->second;
    if (fresh) {
      order.push_back(key);
      g.law = r.law, g.family = r.family, g.mode = enumToString(r.mode);
    }
    ++g.trials;
    // A trial whose gating failed says nothing about the claim: kept out of the worst.
    if (!r.gating_passed) {
      ++g.gating_failed;
      continue;
    }
    g.literal.add(r.robustness.literal, r);
    g.accounted.add(r.robustness.accounted, r);
    g.gas.add(r.robustness.gas, r);
  }
  std::ostringstream md;
  md << "## Robustness\n\nEach claim's robustness per trial (docs/theory.md section 5.6): "
        "positive when it held with margin, negative when it failed; the literal and "
        "accounted claims' is their check's margin (in units of its tolerance), GAS's the "
        "least of (e_tol - |e|inf)/e_tol, (u_tol - |u|)/u_tol (regulation laws) and "
        "1 - V(T)/V(0) at the end. The worst (least) over the main trials whose gating "
        "passed, with that trial's job and seed; `walker falsify` searches for worse.\n\n"
     << "| law | family | mode | trials | gating failed | literal | accounted | GAS |\n"
     << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const std::string& key : order) {
    const Group& g = groups.at(key);
    md << "| " << g.law << " | " << g.family << " | " << g.mode << " | " << g.trials << " | "
       << g.gating_failed << " | " << g.literal.cell() << " | " << g.accounted.cell() << " | "
       << g.gas.cell() << " |\n";
  }
  if (order.empty()) md << "\n(no main trials)\n";
  return md.str() + "\n";
}

std::string falsifySection(const std::vector<TrialRow>& rows) {
  std::ostringstream md;
  std::size_t n = 0;
  auto num = [](double v) {
    if (std::isnan(v)) return std::string("none");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return std::string(buf);
  };
  auto at = [](long i) { return i >= 0 ? std::to_string(i + 1) : std::string("none"); };
  for (const TrialRow& r : rows) {
    if (r.study != verify::Study::falsify) continue;
    if (n++ == 0)
      md << "## Worst cases found\n\nThe suite's falsification searches (`walker falsify` as "
            "jobs: docs/theory.md section 5.7): the least robustness of the claim that "
            "CRS2 + BOBYQA found in the family's box of starts, beside uniform random "
            "sampling's at the same budget; a negative value is a start where the claim "
            "fails. The worst start's State is the row's `falsify.q` and `falsify.u`.\n\n"
         << "| law | claim | family | run | budget | search: worst (simulation) | random: "
            "worst (simulation) | first violation: search / random | gating failures: "
            "search / random |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    const verify::FalsifyRecord& x = r.falsify;
    md << "| " << r.law << " | " << r.finding << " | " << r.family << " | "
       << (r.experiment.empty() ? "the suite's" : "experiment " + r.experiment) << " | " << x.budget
       << " | " << num(x.search_worst) << " (" << at(x.search_worst_at) << ") | "
       << num(x.random_worst) << " (" << at(x.random_worst_at) << ") | "
       << at(x.search_first_violation) << " / " << at(x.random_first_violation) << " | "
       << x.search_gating_failures << " / " << x.random_gating_failures << " |\n";
    if (!r.ok) md << "\n" << r.law << ": " << r.error << "\n\n";
  }
  return n ? md.str() + "\n" : "";
}

}  // namespace walker::report::detail
