// walker-bench's micro-benchmarks: the pure law on a realistic measurement, the hosted
// measurement against the naive dense one, the parts of the measurement, and one control
// step or integrator stage, hosted and bare (benchmarks/README.md).
#include <walker/benchmarks/walker_bench.hpp>

#include <chrono>
#include <string>
#include <vector>

#include <walker/benchmarks/bench_support.hpp>
#include <walker/tests/support/alloc_count.hpp>

namespace walker::bench {
namespace {

using SimTK::Stage;

constexpr double kMinTime = 0.05;  // [s] per repetition of a micro-benchmark

benchmark::internal::Benchmark* micro(benchmark::internal::Benchmark* b, benchmark::TimeUnit unit) {
  return b->Unit(unit)
      ->MinTime(kMinTime)
      ->Repetitions(kRepetitions)
      ->ReportAggregatesOnly(true)
      ->ComputeStatistics("max", maxOf);
}

// ---------------------------------------------------------------------------------------
// Pure law evaluation on a realistic measurement (host.measurement of the warm State).

void lawCase(benchmark::State& st, control::LawId id, int legs) {
  const Walker& w = bench::walker(legs);
  const control::Measurement m = w.host->measurement(w.warm);  // a copy, made before timing
  const control::LawParams p = bench::lawParams(id, w.n);
  control::validate(p, w.n);
  const control::LawState ls;
  control::Evaluation out(w.n);
  control::evaluate(p, m, ls, out);
  long allocs = 0;
  {
    testing::alloc_count::Scope scope;
    for (auto _ : st) {
      control::evaluate(p, m, ls, out);
      benchmark::DoNotOptimize(out.tau.data());
      benchmark::ClobberMemory();
    }
    allocs = scope.allocations();
  }
  st.counters["n"] = w.n;
  st.counters["allocs_per_eval"] = static_cast<double>(allocs) / st.iterations();
}

// ---------------------------------------------------------------------------------------
// Hosted measurement: the host's O(n) operators against the naive dense way.

void hostMeasureCase(benchmark::State& st, int legs) {
  const Walker& w = bench::walker(legs);
  const SimTK::State s = bench::restore(w.model->system(), w.warm);  // restored snapshot
  control::Measurement m(w.n, w.model->footCount());
  w.host->fillMeasurement(s, m);
  long allocs = 0;
  {
    testing::alloc_count::Scope scope;
    for (auto _ : st) {
      w.host->fillMeasurement(s, m);
      benchmark::DoNotOptimize(m.JcT_fg.data());
      benchmark::ClobberMemory();
    }
    allocs = scope.allocations();
  }
  st.counters["n"] = w.n;
  st.counters["allocs_per_call"] = static_cast<double>(allocs) / st.iterations();
  st.counters["feet_in_contact"] = w.feet_in_contact;
}

/// Median time per call [ns] of f over `rounds` batches of `calls`.
template <class F>
double medianNs(F&& f, int rounds, int calls) {
  std::vector<double> t;
  for (int r = 0; r < rounds; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int c = 0; c < calls; ++c) f();
    t.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / calls);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

void naiveMeasureCase(benchmark::State& st, int legs) {
  const Walker& w = bench::walker(legs);
  const SimTK::State s = bench::restore(w.model->system(), w.warm);
  control::Measurement host_m(w.n, w.model->footCount()), m(w.n, w.model->footCount());
  bench::NaiveScratch scratch;
  w.host->fillMeasurement(s, host_m);
  bench::naiveMeasurement(w.host->system(), nullptr, s, m, scratch);
  const double diff = bench::maxDifference(host_m, m);
  if (!(diff < 1e-9)) {
    st.SkipWithError(("naive and host measurements differ by " + std::to_string(diff)).c_str());
    return;
  }
  // The ratio, measured here with both interleaved (the summary also gives the ratio of
  // the two benchmarks' medians).
  double host_ns = 0, naive_ns = 0;
  {
    std::vector<double> h, nv;
    for (int r = 0; r < 5; ++r) {
      h.push_back(medianNs([&] { w.host->fillMeasurement(s, host_m); }, 3, 200));
      nv.push_back(medianNs([&] { bench::naiveMeasurement(w.host->system(), nullptr, s, m, scratch); }, 3, 50));
    }
    std::sort(h.begin(), h.end());
    std::sort(nv.begin(), nv.end());
    host_ns = h[2], naive_ns = nv[2];
  }
  for (auto _ : st) {
    bench::naiveMeasurement(w.host->system(), nullptr, s, m, scratch);
    benchmark::DoNotOptimize(m.JcT_fg.data());
    benchmark::ClobberMemory();
  }
  st.counters["n"] = w.n;
  st.counters["max_diff_vs_host"] = diff;
  st.counters["naive_over_host"] = naive_ns / host_ns;
}

// The parts of the host's measurement (controller/simbody/host_measure.cpp, fillInto), each
// repeated here with the same Simbody calls, to see where its time goes and which parts
// a law that does not read them could skip.
enum class Part { mass_center, multiply_by_m, jacobian_transpose, contact_forces,
                  foot_kinematics, com_spread, fill_scratch };
const char* toString(Part p) {
  switch (p) {
    case Part::mass_center: return "mass_center";
    case Part::multiply_by_m: return "multiplyByM";
    case Part::jacobian_transpose: return "jacobianTranspose";
    case Part::contact_forces: return "contact_forces";
    case Part::foot_kinematics: return "foot_kinematics";
    case Part::com_spread: return "com_spread";
    case Part::fill_scratch: return "scratch_vectors";
  }
  return "?";
}

void partCase(benchmark::State& st, Part part, int legs) {
  using SimTK::SpatialVec;
  using SimTK::Vec3;
  const Walker& w = bench::walker(legs);
  const SimTK::State s = bench::restore(w.model->system(), w.warm);
  const SimTK::SimbodyMatterSubsystem& matter = w.model->matter();
  const auto& feet = w.model->feet();
  const int nb = matter.getNumBodies(), nu = w.model->nu(), nf = w.model->footCount();
  SimTK::Vector_<SpatialVec> F(nb, SpatialVec(Vec3(0), Vec3(0)));
  SimTK::Vector gen(nu), Ms(nu);
  for (int i = 0; i < nf; ++i) F[feet[i].body] = SpatialVec(Vec3(0.001, 0, 0), Vec3(0, 0, 3));
  double sink = 0;
  auto once = [&] {
    switch (part) {
      case Part::mass_center: {
        const Vec3 p = matter.calcSystemMassCenterLocationInGround(s);
        const Vec3 v = matter.calcSystemMassCenterVelocityInGround(s);
        sink += p[2] + v[2];
        break;
      }
      case Part::multiply_by_m:
        matter.multiplyByM(s, w.model->s_z(), Ms);
        sink += Ms[0];
        break;
      case Part::jacobian_transpose:
        matter.multiplyBySystemJacobianTranspose(s, F, gen);
        sink += gen[0];
        break;
      case Part::contact_forces: {
        for (const host::SphereContact& c : w.model->groundContact()->contacts(s))
          sink += c.force[2] + c.point[0] + int(c.body);
        break;
      }
      case Part::foot_kinematics:
        for (int i = 0; i < nf; ++i) {
          const SimTK::MobilizedBody& b = matter.getMobilizedBody(feet[i].body);
          const Vec3 p = b.findStationLocationInGround(s, feet[i].centre_B) - Vec3(0, 0, feet[i].radius);
          const Vec3 v = b.findStationVelocityInGround(s, b.findStationAtGroundPoint(s, p));
          sink += v[0] + (p - b.getBodyOriginLocation(s))[1];
        }
        break;
      case Part::com_spread:
        for (SimTK::MobilizedBodyIndex bi(1); bi < nb; ++bi) {
          const SimTK::MobilizedBody& b = matter.getMobilizedBody(bi);
          const Vec3 r = b.findMassCenterLocationInGround(s) - b.getBodyOriginLocation(s);
          sink += b.getBodyMass(s) * r[0];
        }
        break;
      case Part::fill_scratch: {  // what ControllerHost::fillMeasurement allocates per call
        SimTK::Vector_<SpatialVec> F2(nb);
        SimTK::Vector g2(nu), M2(nu);
        sink += F2.size() + g2.size() + M2.size();
        break;
      }
    }
  };
  once();
  long allocs = 0;
  {
    testing::alloc_count::Scope scope;
    for (auto _ : st) {
      once();
      benchmark::ClobberMemory();
    }
    allocs = scope.allocations();
  }
  benchmark::DoNotOptimize(sink);
  st.counters["n"] = w.n;
  st.counters["allocs_per_call"] = static_cast<double>(allocs) / st.iterations();
}


// ---------------------------------------------------------------------------------------
// One control step: the velocity stage invalidated (as when the integrator changes u)
// and the State realized to Dynamics: kinematics at velocity, contact forces, gravity,
// and (hosted) measure + law + apply + ledger integrands.  "bare" is the System without
// the host.  The "stage" variants invalidate Position and realize Acceleration: the
// whole derivative evaluation an integrator stage pays for.

void stepCase(benchmark::State& st, int legs, bool hosted, Stage invalidate, Stage target) {
  const Walker& w = bench::walker(legs);
  const SimTK::MultibodySystem& sys = hosted ? w.model->system() : w.bare->system();
  SimTK::State s = bench::restore(sys, hosted ? w.warm : w.warm_bare);  // restored snapshot
  sys.realize(s, target);
  long allocs = 0;
  {
    testing::alloc_count::Scope scope;
    for (auto _ : st) {
      s.invalidateAllCacheAtOrAbove(invalidate);
      sys.realize(s, target);
      benchmark::ClobberMemory();
    }
    allocs = scope.allocations();
  }
  st.counters["n"] = w.n;
  st.counters["allocs_per_step"] = static_cast<double>(allocs) / st.iterations();
}

}  // namespace

void registerMicro() {
  using benchmark::RegisterBenchmark;
  for (control::LawId id : control::allLaws())
    for (int legs : kLegCounts)
      micro(RegisterBenchmark(
                ("law/" + std::string(control::toString(id)) + "/" + legsName(legs)).c_str(),
                [id, legs](benchmark::State& st) { lawCase(st, id, legs); }),
            benchmark::kNanosecond);
  for (int legs : kLegCounts) {
    micro(RegisterBenchmark(("measure/host/" + legsName(legs)).c_str(),
                            [legs](benchmark::State& st) { hostMeasureCase(st, legs); }),
          benchmark::kMicrosecond);
    micro(RegisterBenchmark(("measure/naive/" + legsName(legs)).c_str(),
                            [legs](benchmark::State& st) { naiveMeasureCase(st, legs); }),
          benchmark::kMicrosecond);
  }
  for (Part part : {Part::mass_center, Part::multiply_by_m, Part::jacobian_transpose,
                    Part::contact_forces, Part::foot_kinematics, Part::com_spread, Part::fill_scratch})
    for (int legs : {4, 12})
      micro(RegisterBenchmark(("part/" + std::string(toString(part)) + "/" + legsName(legs)).c_str(),
                              [part, legs](benchmark::State& st) { partCase(st, part, legs); }),
            benchmark::kMicrosecond);
  for (int legs : kLegCounts)
    for (bool hosted : {true, false}) {
      const std::string who = hosted ? "hosted/" : "bare/";
      micro(RegisterBenchmark(("step/" + who + legsName(legs)).c_str(),
                              [legs, hosted](benchmark::State& st) {
                                stepCase(st, legs, hosted, Stage::Velocity, Stage::Dynamics);
                              }),
            benchmark::kMicrosecond);
      micro(RegisterBenchmark(("stage/" + who + legsName(legs)).c_str(),
                              [legs, hosted](benchmark::State& st) {
                                stepCase(st, legs, hosted, Stage::Position, Stage::Acceleration);
                              }),
            benchmark::kMicrosecond);
    }
}

}  // namespace walker::bench
