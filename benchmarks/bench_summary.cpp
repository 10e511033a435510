// walker-bench's reporting: the results collected as the runs are reported, and the summary
// printed after them (the growth exponents, the targets of benchmarks/README.md).
#include <walker/benchmarks/walker_bench.hpp>

#include <iomanip>
#include <ostream>
#include <sstream>
#include <thread>

#include <walker/benchmarks/bench_support.hpp>
#include <walker/controller/laws.hpp>

namespace walker::bench {
namespace {

double toNs(benchmark::TimeUnit u) {
  switch (u) {
    case benchmark::kNanosecond: return 1;
    case benchmark::kMicrosecond: return 1e3;
    case benchmark::kMillisecond: return 1e6;
    case benchmark::kSecond: return 1e9;
  }
  return 1;
}

std::string fmtTime(double ns) {
  if (!std::isfinite(ns)) return "-";
  std::ostringstream os;
  os << std::setprecision(3);
  if (ns < 1e3) os << ns << " ns";
  else if (ns < 1e6) os << ns / 1e3 << " us";
  else if (ns < 1e9) os << ns / 1e6 << " ms";
  else os << ns / 1e9 << " s";
  return os.str();
}

/// Least-squares slope of log t against log n.
double fitExponent(const std::vector<std::pair<double, double>>& nt) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double k = static_cast<double>(nt.size());
  for (auto [n, t] : nt) {
    const double x = std::log(n), y = std::log(t);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

}  // namespace

void Collector::ReportRuns(const std::vector<Run>& runs) {
  inner_->ReportRuns(runs);
  for (const Run& r : runs) {
    const std::string name = r.run_name.function_name;
    Result& res = results_[name];
    if (order_.empty() || order_.back() != name) order_.push_back(name);
    if (r.error_occurred) {
      res.error = true;
      res.label = r.error_message;
      continue;
    }
    // Micro-benchmarks: CPU time (single-threaded; on this shared machine wall time
    // also counts other processes' time slices).  Throughput: the manual wall time.
    const bool wall = name.rfind("sim/", 0) == 0;
    const double ns = (wall ? r.GetAdjustedRealTime() : r.GetAdjustedCPUTime()) * toNs(r.time_unit);
    const bool single = r.run_type == Run::RT_Iteration;
    if (single || r.aggregate_name == "median") {
      res.median_ns = ns;
      for (const auto& [k, c] : r.counters) res.counters[k] = c.value;
      res.label = r.report_label;
    }
    if (single || r.aggregate_name == "max") {
      res.max_ns = ns;
      for (const auto& [k, c] : r.counters) res.counters_max[k] = c.value;
    }
  }
}

void summary(const Collector& c, std::ostream& out) {
  const auto& R = c.results();
  auto get = [&](const std::string& name) -> const Result* {
    auto it = R.find(name);
    return it == R.end() || it->second.error ? nullptr : &it->second;
  };
  out << "\n==== walker-bench summary: median, max of " << kRepetitions
      << " repetitions of CPU time (sim/: wall time of 1 run) ====\n";
  out << "machine: " << std::thread::hardware_concurrency() << " cores, " << bench::cpuModel()
      << ", Debian Simbody 3.7\n\n";
  out << std::left << std::setw(34) << "benchmark" << std::right << std::setw(12) << "median"
      << std::setw(12) << "max" << "  counters (median)\n";
  for (const std::string& name : c.order()) {
    const Result& r = R.at(name);
    out << std::left << std::setw(34) << name << std::right;
    if (r.error) {
      out << "  ERROR: " << r.label << "\n";
      continue;
    }
    out << std::setw(12) << fmtTime(r.median_ns) << std::setw(12) << fmtTime(r.max_ns) << "  ";
    for (const auto& [k, v] : r.counters) {
      if (k == "n" || k == "tol_J" || k == "t_end") continue;
      out << k << "=" << std::setprecision(3) << v << " ";
    }
    if (!r.label.empty()) out << "[" << r.label << "]";
    out << "\n";
  }

  // Growth with n.
  out << "\ngrowth with n (least squares of log t vs log n over legs 4, 6, 8, 12 = n 14..38):\n";
  std::map<std::string, double> exponents;
  std::vector<std::string> families;
  for (control::LawId id : control::allLaws()) families.push_back(std::string("law/") + control::toString(id));
  for (const char* f : {"measure/host", "measure/naive", "step/hosted", "step/bare", "stage/hosted", "stage/bare"})
    families.push_back(f);
  for (const std::string& fam : families) {
    std::vector<std::pair<double, double>> nt;
    std::ostringstream pts;
    for (int legs : kLegCounts)
      if (const Result* r = get(fam + "/" + legsName(legs))) {
        const double n = r->counters.count("n") ? r->counters.at("n") : 3 * legs + 2;
        nt.emplace_back(n, r->median_ns);
        pts << " n=" << n << ":" << fmtTime(r->median_ns);
      }
    if (nt.size() < 2) continue;
    const double e = fitExponent(nt);
    exponents[fam] = e;
    out << "  " << std::left << std::setw(16) << fam << std::right << " exponent "
        << std::fixed << std::setprecision(2) << e << std::defaultfloat << "  (" << pts.str() << " )\n";
  }
  out << "  naive/host measurement ratio (medians):";
  for (int legs : kLegCounts) {
    const Result *h = get("measure/host/" + legsName(legs)), *nv = get("measure/naive/" + legsName(legs));
    if (h && nv) out << " n=" << 3 * legs + 2 << ": " << std::setprecision(3) << nv->median_ns / h->median_ns << "x";
  }
  out << "\n";

  // Targets (benchmarks/README.md).
  out << "\ntargets:\n";
  auto verdict = [&](bool met, const std::string& what, const std::string& detail) {
    out << "  [" << (met ? "met " : "MISS") << "] " << what << ": " << detail << "\n";
  };
  {
    double worst = 0, worst_allocs = 0;
    std::string worst_law;
    bool any = false;
    for (control::LawId id : control::allLaws())
      if (const Result* r = get(std::string("law/") + control::toString(id) + "/legs:4")) {
        any = true;
        if (r->median_ns > worst) worst = r->median_ns, worst_law = control::toString(id);
        worst_allocs = std::max(worst_allocs, r->counters_max.count("allocs_per_eval")
                                                  ? r->counters_max.at("allocs_per_eval") : 0.0);
      }
    if (any) {
      std::ostringstream d;
      d << "slowest law " << worst_law << " " << fmtTime(worst) << " median (" << std::setprecision(2)
        << worst / 100.0 << "x the target); max allocations per evaluation " << worst_allocs;
      verdict(worst <= 100 && worst_allocs == 0, "pure law <= 100 ns median, 0 allocations, n = 14", d.str());
    }
  }
  if (const Result* h = get("measure/host/legs:4")) {
    const Result* nv = get("measure/naive/legs:4");
    std::ostringstream d;
    d << fmtTime(h->median_ns) << " median";
    if (nv) d << ", naive " << fmtTime(nv->median_ns) << " = " << std::setprecision(3)
              << nv->median_ns / h->median_ns << "x slower";
    verdict(h->median_ns <= 3000 && (!nv || nv->median_ns >= 5 * h->median_ns),
            "hosted measurement <= 3 us and >= 5x faster than naive (n = 14)", d.str());
  }
  for (const char* fam : {"law/eq27", "measure/host"})
    if (exponents.count(fam)) {
      std::ostringstream d;
      d << std::setprecision(3) << exponents[fam];
      verdict(exponents[fam] <= 1.2, std::string("growth exponent <= 1.2, ") + fam, d.str());
    }
  for (const char* integ : {"cpodes", "rk-merson"})
    if (const Result* r = get(std::string("sim/eq22/ideal/") + integ)) {
      const double f = r->counters.at("sim_s_per_wall_s");
      std::ostringstream d;
      d << std::setprecision(3) << f << "x real time" << (r->counters.at("finished") ? "" : " (did not finish)");
      verdict(f >= 1, std::string("continuous regularized PSS stance (eq22) >= 1x real time, ") + integ, d.str());
    }
  if (const Result* r = get("sim/eq22/ideal-eps0.1/cpodes")) {
    const double f = r->counters.at("sim_s_per_wall_s");
    std::ostringstream d;
    d << std::setprecision(3) << f << "x real time, Pi " << r->counters.at("Pi_J") << " J";
    verdict(f >= 1, "same with eps = 0.1 (suggested), cpodes", d.str());
  }
  for (const char* integ : {"cpodes", "rk-merson"})
    if (const Result* r = get(std::string("sim/eq27/realistic/") + integ)) {
      const double f = r->counters.at("sim_s_per_wall_s");
      std::ostringstream d;
      d << std::setprecision(3) << f << "x real time (sinusoid tracking standing in for walking; exact sensors)";
      verdict(f >= 5, std::string("realistic tier 1 kHz walking >= 5x real time, ") + integ, d.str());
    }

  // Issue 10's targets, each speed figure with the residuals of the same run.
  out << "\nissue 10 targets (speed, then physics balance and closure of the same run):\n";
  auto residuals = [](const Result& r) {
    std::ostringstream d;
    d << std::setprecision(2) << "; physics " << r.counters.at("physics_J") << " J";
    if (r.counters.count("closure_J"))
      d << ", closure " << r.counters.at("closure_J") << " J ("
        << r.counters.at("closure_over_tol") << " x tol)";
    else
      d << ", closure: none (no claim)";
    if (r.counters.count("finished") && !r.counters.at("finished")) d << ", DID NOT FINISH";
    return d.str();
  };
  auto speed = [&](const std::string& name, double target, const std::string& what) {
    const Result* r = get(name);
    if (!r) return;
    const double f = r->counters.at("sim_s_per_wall_s");
    std::ostringstream d;
    d << std::setprecision(3) << f << "x real time (" << name << ")" << residuals(*r);
    verdict(f >= target && (!r->counters.count("finished") || r->counters.at("finished")), what, d.str());
  };
  for (const std::string integ : {"rk-merson", "rk-merson-fixed"}) {
    speed("sim/eq22/realistic/" + integ, 5,
          "eq22, sampled 1 kHz, stance, sim/wall >= 5 (" + integ + ")");
    speed("sim/eq36/realistic-walk/" + integ, 5,
          "realistic crawl, eq36, 1 kHz, sim/wall >= 5 (" + integ + ")");
    if (const Result* pd = get("sim/pd/realistic/" + integ)) {
      const double pd_cost = 1 / pd->counters.at("sim_s_per_wall_s");
      double worst = 0;
      std::string worst_law;
      std::ostringstream all;
      for (control::LawId id : control::allLaws()) {
        if (id == control::LawId::pd) continue;
        const Result* r = get(std::string("sim/") + control::toString(id) + "/realistic/" + integ);
        if (!r) continue;
        const double ratio = (1 / r->counters.at("sim_s_per_wall_s")) / pd_cost;
        all << " " << control::toString(id) << " " << std::setprecision(3) << ratio << "x"
            << residuals(*r) << "\n     ";
        if (ratio > worst) worst = ratio, worst_law = control::toString(id);
      }
      std::ostringstream d;
      d << "worst " << worst_law << " " << std::setprecision(3) << worst
        << "x PD's wall per simulated s (pd " << pd->counters.at("sim_s_per_wall_s")
        << "x real time" << residuals(*pd) << "):\n     " << all.str();
      verdict(worst > 0 && worst <= 2, "every law, sampled 1 kHz, " + integ + ", <= 2x PD's cost",
              d.str());
    }
  }
  speed("sim/eq22/ideal/cpodes", 2, "continuous regularized eq22, sim/wall >= 2");
  // Issue 22: 07d4d56 ran it at about 21x real time, 81a9628 at 1-1.4x.
  speed("sim/pd/ideal/cpodes/stand-20s", 15,
        "issue 22: walker simulate's 20 s pd stand (continuous, cpodes), sim/wall >= 15");
  if (const Result* h = get("measure/host/legs:4")) {
    std::ostringstream d;
    d << fmtTime(h->median_ns) << " median (micro-benchmark: no residuals)";
    verdict(h->median_ns <= 3000, "hosted measurement, n = 14, <= 3 us", d.str());
  }
  for (const char* name : {"sim/pd/ideal/cpodes/out", "sim/eq22/realistic/rk-merson/out"})
    if (const Result* r = get(name)) {
      const double share = r->counters.at("out_share");
      std::ostringstream d;
      d << std::setprecision(3) << "out_share " << share << " (max " << r->counters.at("out_share_max")
        << ", commit " << r->counters.at("commit_share") << "), wall with / without output "
        << r->counters.at("wall_ratio") << " (" << name << ")" << residuals(*r);
      verdict(share <= 0.10, "trajectory writing <= 10 % of a run", d.str());
    }
}

}  // namespace walker::bench
