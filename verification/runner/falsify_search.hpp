// The search of `walker falsify` (docs/theory.md section 5.7), apart from what it searches:
// a box of real parameters, an objective that runs one trial at a point and returns its
// robustness (verification/checks/robustness.hpp) and whether the trial's gating passed, and two
// ways to spend a budget of evaluations on it: a derivative-free global search (NLopt's
// CRS2 with local mutation, then BOBYQA from the best point found) and seeded uniform
// random sampling, the baseline.  A point whose gating failed is never a counterexample:
// it is recorded as such, scored kGatingPenalty for the optimiser (which it then avoids),
// and left out of the best-so-far curve.  No Simbody here: tests feed it any objective.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace walker::verify {

/// The box searched: lo[i] <= x[i] <= hi[i]; a coordinate with lo == hi is held there.
struct SearchBox {
  std::vector<std::string> names;
  std::vector<double> lo, hi;
};

struct Evaluation {
  double robustness = std::numeric_limits<double>::quiet_NaN();
  bool gating_passed = false;  ///< every gating check passed: the robustness counts
  std::string note;            ///< why the gating failed, when it did
  std::string record;          ///< what the objective keeps of the trial (falsify: its row)
};

/// Runs one trial at a point of the box.  Called from one thread at a time by search(),
/// from several at once by randomSampling() with threads > 1.
using Objective = std::function<Evaluation(const std::vector<double>& x)>;

/// What the optimiser is told for a point whose gating failed (large and finite: BOBYQA's
/// quadratic model cannot take an infinity).
constexpr double kGatingPenalty = 1e9;

struct SearchOptions {
  int budget = 200;  ///< evaluations in all, >= 1
  std::uint64_t seed = 1;
  /// The share of the budget the global phase gets; BOBYQA gets the rest.
  double global_fraction = 0.6;
};

struct Trace {
  std::vector<double> x;
  Evaluation e;
  std::string phase;  ///< "crs2", "bobyqa" or "random"
};

struct SearchResult {
  std::vector<Trace> evaluations;  ///< in the order they ran
  /// The least robustness among the evaluations whose gating passed, after each evaluation
  /// (NaN until the first such); its last value is the result.
  std::vector<double> best_so_far;
  long best = -1;             ///< the index of the least-robust gating-passed evaluation
  long first_violation = -1;  ///< the first gating-passed evaluation with robustness < 0
  long gating_failures = 0;
  double worst() const;  ///< best_so_far.back(), NaN when no evaluation passed gating
};

/// The global search: CRS2-LM (nlopt::GN_CRS2_LM, population max(n + 1, min(10 (n + 1),
/// global budget / 2)), NLopt's generator seeded with `seed`) over the box scaled to the
/// unit cube, then BOBYQA (nlopt::LN_BOBYQA, initial step a tenth of the box) from the best
/// point, for exactly `budget` evaluations in all.  Deterministic for a given seed.
/// Throws std::invalid_argument for a budget < 1 or an empty or inverted box.
SearchResult search(const SearchBox& box, const Objective& f, const SearchOptions& opt);

/// `budget` points uniform in the box from SplitMix64(seed) (coordinate by coordinate, in
/// order), evaluated on `threads` threads; the result does not depend on `threads`.
SearchResult randomSampling(const SearchBox& box, const Objective& f, int budget,
                            std::uint64_t seed, int threads);

}  // namespace walker::verify
