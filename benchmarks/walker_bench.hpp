// walker-bench's parts (benchmarks/README.md): the micro-benchmarks of the law, the
// measurement and the control step (bench_micro.cpp), the simulation and verification
// throughput cases (bench_sim.cpp), and the reporter and the summary with the growth
// exponents and the targets (bench_summary.cpp); walker_bench.cpp's main runs them.
#pragma once

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

namespace walker::bench {

inline constexpr int kLegCounts[] = {4, 6, 8, 12};  // n = 14, 20, 26, 38
inline constexpr int kRepetitions = 10;

inline double maxOf(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

inline std::string legsName(int legs) { return "legs:" + std::to_string(legs); }

/// Registers the micro-benchmarks law/, measure/, part/, step/ and stage/ (bench_micro.cpp).
void registerMicro();
/// Registers the throughput cases sim/ and verify/ (bench_sim.cpp), after the micro ones.
void registerThroughput();

// Reporting: the display reporter chosen by --benchmark_format, wrapped to collect the
// results for the summary printed after the run (bench_summary.cpp).

struct Result {
  double median_ns = NAN, max_ns = NAN;
  std::map<std::string, double> counters;  // medians (or the single run's values)
  std::map<std::string, double> counters_max;
  std::string label;
  bool error = false;
};

class Collector : public benchmark::BenchmarkReporter {
 public:
  explicit Collector(benchmark::BenchmarkReporter* inner) : inner_(inner) {}
  bool ReportContext(const Context& c) override { return inner_->ReportContext(c); }
  void ReportRuns(const std::vector<Run>& runs) override;
  void Finalize() override { inner_->Finalize(); }
  bool machineReadable() const {
    return dynamic_cast<benchmark::ConsoleReporter*>(inner_) == nullptr;
  }
  const std::map<std::string, Result>& results() const { return results_; }
  const std::vector<std::string>& order() const { return order_; }

 private:
  benchmark::BenchmarkReporter* inner_;  // the library's default reporter (not owned)
  std::map<std::string, Result> results_;
  std::vector<std::string> order_;
};

/// The summary after the run: every case's median, max and counters, the growth with n,
/// and the targets of benchmarks/README.md with their verdicts.
void summary(const Collector& c, std::ostream& out);

}  // namespace walker::bench
