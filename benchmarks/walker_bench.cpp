// walker-bench: controller loop timing, hosted measurement, simulation throughput and
// growth with n (Google Benchmark).  See benchmarks/README.md for the cases, the targets
// and the latest results.
//
//   walker-bench                              console table, then a summary with the
//                                             growth exponents and the targets
//   walker-bench --benchmark_format=json      JSON on stdout (the summary goes to stderr)
//   walker-bench --benchmark_filter=law/      any subset
//
// Every input is prepared before timing: hosted walkers are warmed to a realistic state
// (bench_support.hpp) and each batch starts from a copy of that snapshot.  The cases are
// bench_micro.cpp and bench_sim.cpp, the summary bench_summary.cpp (walker_bench.hpp).
#include <benchmark/benchmark.h>

#include <iostream>
#include <string>
#include <vector>

#include <walker/benchmarks/bench_support.hpp>
#include <walker/benchmarks/walker_bench.hpp>
#include <walker/benchmarks/work_precision.hpp>
#include <walker/tests/support/alloc_count.hpp>

using namespace walker;

namespace {

/// Checks that the allocation counter sees an Eigen (malloc) and an operator new
/// allocation, so that a count of 0 means something.
bool allocCounterWorks() {
  long eigen = 0, cxx = 0;
  {
    testing::alloc_count::Scope s;
    Eigen::VectorXd v(64);
    benchmark::DoNotOptimize(v.data());
    eigen = s.allocations();
  }
  {
    testing::alloc_count::Scope s;
    auto* p = new std::vector<int>(16);
    benchmark::DoNotOptimize(p->data());
    delete p;
    cxx = s.allocations();
  }
  return eigen > 0 && cxx > 0;
}

}  // namespace

int main(int argc, char** argv) {
  // The work-precision study (benchmarks/work_precision.cpp) is not a Google Benchmark run.
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--work-precision") return bench::workPrecisionMain(argc, argv);
  if (!allocCounterWorks()) {
    std::cerr << "walker-bench: the allocation counter does not see malloc / operator new\n";
    return 1;
  }
  benchmark::AddCustomContext("cpu_model", bench::cpuModel());
  benchmark::AddCustomContext("simbody", "Debian libsimbody3.7 (3.7+dfsg)");
  benchmark::AddCustomContext("malloc_interposed", testing::alloc_count::mallocInterposed() ? "yes" : "no");
  bench::registerMicro();
  bench::registerThroughput();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  bench::Collector collector(benchmark::CreateDefaultDisplayReporter());
  benchmark::RunSpecifiedBenchmarks(&collector);
  bench::summary(collector, collector.machineReadable() ? std::cerr : std::cout);
  benchmark::Shutdown();
  return 0;
}