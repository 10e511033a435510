#include <walker/verification/runner/falsify_search.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <thread>

#include <nlopt.hpp>

#include <walker/core/split_mix64.hpp>

namespace walker::verify {

namespace {

void checkBox(const SearchBox& box) {
  if (box.lo.empty() || box.lo.size() != box.hi.size())
    throw std::invalid_argument("falsify: an empty box, or bounds of different lengths");
  for (std::size_t i = 0; i < box.lo.size(); ++i)
    if (!(box.lo[i] <= box.hi[i]))
      throw std::invalid_argument("falsify: box coordinate " +
                                  (i < box.names.size() ? box.names[i] : std::to_string(i)) +
                                  " has lo > hi (or NaN)");
}

/// Appends one evaluation and updates the curve, the best and the first violation.
void record(SearchResult& r, Trace t) {
  const long i = static_cast<long>(r.evaluations.size());
  double best = r.best_so_far.empty() ? std::nan("") : r.best_so_far.back();
  if (t.e.gating_passed && !std::isnan(t.e.robustness)) {
    if (std::isnan(best) || t.e.robustness < best) best = t.e.robustness, r.best = i;
    if (t.e.robustness < 0 && r.first_violation < 0) r.first_violation = i;
  } else {
    ++r.gating_failures;
  }
  r.best_so_far.push_back(best);
  r.evaluations.push_back(std::move(t));
}

/// The optimiser's view: the free coordinates scaled to [0, 1].
struct Scaled {
  const SearchBox& box;
  const Objective& f;
  SearchResult& out;
  int budget;
  std::vector<std::size_t> free;
  std::string phase;

  std::vector<double> full(const double* u) const {
    std::vector<double> x = box.lo;
    for (std::size_t k = 0; k < free.size(); ++k) {
      const std::size_t i = free[k];
      x[i] = std::clamp(box.lo[i] + u[k] * (box.hi[i] - box.lo[i]), box.lo[i], box.hi[i]);
    }
    return x;
  }
  double operator()(const double* u) {
    if (static_cast<int>(out.evaluations.size()) >= budget) throw nlopt::forced_stop();
    std::vector<double> x = full(u);
    Evaluation e = f(x);
    const double value = e.gating_passed && std::isfinite(e.robustness) ? e.robustness
                         : e.gating_passed && e.robustness < 0          ? -kGatingPenalty
                                                                        : kGatingPenalty;
    record(out, Trace{std::move(x), std::move(e), phase});
    return value;
  }
  static double call(unsigned, const double* u, double*, void* self) {
    return (*static_cast<Scaled*>(self))(u);
  }
};

/// Runs `algorithm` from `u0` for at most `evaluations`; the optimiser's own failures
/// (roundoff, a forced stop at the budget) end the phase, not the search.
void runPhase(Scaled& s, nlopt::algorithm algorithm, std::vector<double>& u0, int evaluations,
              int population, double step) {
  if (evaluations <= 0) return;
  const unsigned n = static_cast<unsigned>(s.free.size());
  nlopt::opt o(algorithm, n);
  o.set_lower_bounds(std::vector<double>(n, 0.0));
  o.set_upper_bounds(std::vector<double>(n, 1.0));
  o.set_min_objective(&Scaled::call, &s);
  o.set_maxeval(evaluations);
  if (population > 0) o.set_population(static_cast<unsigned>(population));
  if (step > 0) o.set_initial_step(step);
  double value = 0;
  try {
    o.optimize(u0, value);
  } catch (const nlopt::forced_stop&) {
  } catch (const nlopt::roundoff_limited&) {
  } catch (const std::runtime_error&) {  // nlopt's generic failure (NLOPT_FAILURE)
  }
}

}  // namespace

double SearchResult::worst() const {
  return best_so_far.empty() ? std::nan("") : best_so_far.back();
}

SearchResult search(const SearchBox& box, const Objective& f, const SearchOptions& opt) {
  checkBox(box);
  if (opt.budget < 1)
    throw std::invalid_argument("falsify: budget " + std::to_string(opt.budget) +
                                ": expected at least 1 simulation");
  SearchResult out;
  Scaled s{box, f, out, opt.budget, {}, "crs2"};
  for (std::size_t i = 0; i < box.lo.size(); ++i)
    if (box.lo[i] < box.hi[i]) s.free.push_back(i);
  if (s.free.empty()) {  // a single point
    record(out, Trace{box.lo, f(box.lo), "crs2"});
    return out;
  }
  const int n = static_cast<int>(s.free.size());
  nlopt::srand(opt.seed);
  const int global = std::max(1, static_cast<int>(std::lround(opt.global_fraction * opt.budget)));
  const int population = std::max(n + 1, std::min(10 * (n + 1), global / 2));
  std::vector<double> u(static_cast<std::size_t>(n), 0.5);
  // CRS2 needs its population evaluated before it moves; below that, sample only.
  runPhase(s, nlopt::GN_CRS2_LM, u, global, population, 0);
  // BOBYQA from the best point found, its first steps a tenth of the box, then a hundredth
  // if it stopped early.
  for (double step : {0.1, 0.01, 0.001}) {
    const int left = opt.budget - static_cast<int>(out.evaluations.size());
    if (left <= 0) break;
    if (out.best >= 0) {
      const std::vector<double>& xb = out.evaluations[static_cast<std::size_t>(out.best)].x;
      for (int k = 0; k < n; ++k) {
        const std::size_t i = s.free[static_cast<std::size_t>(k)];
        u[static_cast<std::size_t>(k)] = (xb[i] - box.lo[i]) / (box.hi[i] - box.lo[i]);
      }
    }
    s.phase = "bobyqa";
    const std::size_t before = out.evaluations.size();
    runPhase(s, nlopt::LN_BOBYQA, u, left, 0, step);
    if (out.evaluations.size() == before) break;
  }
  return out;
}

SearchResult randomSampling(const SearchBox& box, const Objective& f, int budget,
                            std::uint64_t seed, int threads) {
  checkBox(box);
  if (budget < 1)
    throw std::invalid_argument("falsify: budget " + std::to_string(budget) +
                                ": expected at least 1 simulation");
  SplitMix64 rng(seed);
  std::vector<std::vector<double>> points(static_cast<std::size_t>(budget));
  for (auto& x : points) {
    x.resize(box.lo.size());
    for (std::size_t i = 0; i < x.size(); ++i)
      x[i] = box.lo[i] < box.hi[i] ? rng.uniform(box.lo[i], box.hi[i]) : box.lo[i];
  }
  std::vector<Evaluation> results(points.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; (i = next++) < points.size();) results[i] = f(points[i]);
  };
  const int n = std::clamp(threads, 1, budget);
  std::vector<std::thread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  SearchResult out;
  for (std::size_t i = 0; i < points.size(); ++i)
    record(out, Trace{points[i], results[i], "random"});
  return out;
}

}  // namespace walker::verify
