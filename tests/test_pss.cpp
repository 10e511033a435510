// Tests of the power-shaping signal (controller/pss.hpp) against references written here
// from docs/theory.md section 3, not against the code under test.
//
// Random inputs come from one seed (WALKER_TEST_SEED in the environment, else a fixed
// default); every failure message prints it.
#include <boost/test/unit_test.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <walker/controller/pss.hpp>

using namespace walker::control;

namespace {

std::uint64_t testSeed() {
  if (const char* s = std::getenv("WALKER_TEST_SEED")) return std::strtoull(s, nullptr, 10);
  return 20240611;
}

constexpr PssForm kForms[] = {PssForm::paper, PssForm::min_norm, PssForm::regularized};

// --- reference forms, straight from docs/theory.md section 3 -------------------------------------

/// Paper (2): A = {i : |q̇_i| > ε}, r = |A|, v_i = 1/(r q̇_i) on A.
std::vector<double> refPaper(const std::vector<double>& qd, double eps) {
  int r = 0;
  for (double x : qd) r += std::fabs(x) > eps ? 1 : 0;
  std::vector<double> v(qd.size(), 0.0);
  for (std::size_t i = 0; i < qd.size(); ++i)
    if (std::fabs(qd[i]) > eps) v[i] = 1.0 / (r * qd[i]);
  return v;
}
/// Minimum norm: v = q̇/|q̇|² when |q̇| > ε, else 0.
std::vector<double> refMinNorm(const std::vector<double>& qd, double eps) {
  double n2 = 0;
  for (double x : qd) n2 += x * x;
  std::vector<double> v(qd.size(), 0.0);
  if (std::sqrt(n2) > eps)
    for (std::size_t i = 0; i < qd.size(); ++i) v[i] = qd[i] / n2;
  return v;
}
/// Regularized: v = q̇/max(|q̇|², ε²).
std::vector<double> refRegularized(const std::vector<double>& qd, double eps) {
  double n2 = 0;
  for (double x : qd) n2 += x * x;
  const double den = std::max(n2, eps * eps);
  std::vector<double> v(qd.size(), 0.0);
  for (std::size_t i = 0; i < qd.size(); ++i) v[i] = qd[i] / den;
  return v;
}
std::vector<double> refPss(PssForm f, const std::vector<double>& qd, double eps) {
  switch (f) {
    case PssForm::paper: return refPaper(qd, eps);
    case PssForm::min_norm: return refMinNorm(qd, eps);
    case PssForm::regularized: return refRegularized(qd, eps);
  }
  return {};
}

Eigen::VectorXd toEigen(const std::vector<double>& x) {
  return Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()));
}
std::vector<double> toStd(const Eigen::VectorXd& x) { return {x.data(), x.data() + x.size()}; }
double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}
double norm(const std::vector<double>& a) { return std::sqrt(dot(a, a)); }

/// Random joint rates of size n: each component uniform in ±amp, and a random subset
/// scaled down by 1e-3 (so that the paper form's active set is a proper subset).
std::vector<double> randomRates(std::mt19937_64& rng, int n, double amp) {
  std::uniform_real_distribution<double> u(-amp, amp);
  std::bernoulli_distribution small(0.3);
  std::vector<double> qd(n);
  for (double& x : qd) x = u(rng) * (small(rng) ? 1e-3 : 1.0);
  return qd;
}

Eigen::VectorXd evalV(PssForm f, double eps, const std::vector<double>& qd, bool* active) {
  PssParams p;
  p.form = f;
  p.eps = eps;
  Eigen::VectorXd qe = toEigen(qd), v(qe.size());
  v.setConstant(std::numeric_limits<double>::quiet_NaN());  // every element must be written
  const bool a = pssVector(p, qe, v);
  if (active) *active = a;
  return v;
}

}  // namespace

BOOST_AUTO_TEST_CASE(matches_reference_forms) {
  const std::uint64_t seed = testSeed();
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> nd(1, 30);
  std::uniform_real_distribution<double> logamp(-4, 1);
  for (int k = 0; k < 3000; ++k) {
    const int n = nd(rng);
    const double eps = 1e-2;
    const auto qd = randomRates(rng, n, std::pow(10.0, logamp(rng)));
    for (PssForm f : kForms) {
      bool active = false;
      const Eigen::VectorXd v = evalV(f, eps, qd, &active);
      const auto ref = refPss(f, qd, eps);
      const double scale = 1.0 + toEigen(ref).lpNorm<Eigen::Infinity>();
      const double err = (v - toEigen(ref)).lpNorm<Eigen::Infinity>();
      BOOST_TEST(err <= 1e-14 * scale, "seed " << seed << " trial " << k << " form "
                                               << toString(f) << " n " << n << ": |v - ref| = "
                                               << err);
      if (f == PssForm::paper)  // joints outside the active set get exactly nothing
        for (int i = 0; i < n; ++i)
          if (!(std::fabs(qd[i]) > eps))
            BOOST_TEST(v[i] == 0.0, "seed " << seed << " trial " << k << " joint " << i
                                            << ": v_i = " << v[i] << " outside the active set");
      double n2 = dot(qd, qd);
      bool ref_active = false;
      if (f == PssForm::paper)
        ref_active =
            std::any_of(qd.begin(), qd.end(), [&](double x) { return std::fabs(x) > eps; });
      else if (f == PssForm::min_norm)
        ref_active = std::sqrt(n2) > eps;
      else
        ref_active = std::sqrt(n2) >= eps;
      // At |q̇| == ε exactly the rounding of sqrt may differ; random data never lands there.
      BOOST_TEST(active == ref_active,
                 "seed " << seed << " trial " << k << " form " << toString(f) << ": active");
    }
  }
}

BOOST_AUTO_TEST_CASE(identity_above_threshold) {
  // q̇ᵀv = 1 exactly (to rounding) for every form when the PSS is active.
  const std::uint64_t seed = testSeed() + 1;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> nd(1, 30);
  std::uniform_real_distribution<double> logamp(-1.5, 1.5);
  for (int k = 0; k < 3000; ++k) {
    const int n = nd(rng);
    const double eps = 1e-2;
    auto qd = randomRates(rng, n, std::pow(10.0, logamp(rng)));
    qd[std::uniform_int_distribution<int>(0, n - 1)(rng)] = 0.5;  // above ε for all forms
    for (PssForm f : kForms) {
      bool active = false;
      const Eigen::VectorXd v = evalV(f, eps, qd, &active);
      BOOST_TEST(active, "seed " << seed << " trial " << k << " form " << toString(f));
      const double qv = dot(qd, toStd(v));
      BOOST_TEST(std::fabs(qv - 1.0) <= 1e-13, "seed " << seed << " trial " << k << " form "
                                                        << toString(f) << ": q'v = " << qv);
    }
  }
}

BOOST_AUTO_TEST_CASE(below_threshold) {
  // |q̇| < ε (so every |q̇_i| < ε): v = 0 for the dead-band forms, q̇ᵀv = |q̇|²/ε² regularized.
  const std::uint64_t seed = testSeed() + 2;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> nd(1, 30);
  std::uniform_real_distribution<double> frac(0.0, 0.999);
  for (int k = 0; k < 2000; ++k) {
    const int n = nd(rng);
    const double eps = std::pow(10.0, std::uniform_real_distribution<double>(-4, 0)(rng));
    auto qd = randomRates(rng, n, 1.0);
    const double target = frac(rng) * eps, nq = norm(qd);
    if (nq == 0) continue;
    for (double& x : qd) x *= target / nq;
    const double n2 = dot(qd, qd);
    if (!(std::sqrt(n2) < eps)) continue;
    for (PssForm f : kForms) {
      bool active = true;
      const Eigen::VectorXd v = evalV(f, eps, qd, &active);
      BOOST_TEST(!active, "seed " << seed << " trial " << k << " form " << toString(f));
      BOOST_TEST(v.allFinite(), "seed " << seed << " trial " << k << " form " << toString(f));
      if (f == PssForm::regularized) {
        const double qv = dot(qd, toStd(v)), want = n2 / (eps * eps);
        BOOST_TEST(std::fabs(qv - want) <= 1e-13 * (1 + want),
                   "seed " << seed << " trial " << k << ": q'v = " << qv << ", |q|^2/eps^2 = "
                           << want);
        BOOST_TEST(v.norm() <= (1.0 / eps) * (1 + 1e-14),
                   "seed " << seed << " trial " << k << ": |v| > 1/eps");
      } else {
        BOOST_TEST(v.isZero(0.0), "seed " << seed << " trial " << k << " form " << toString(f)
                                          << ": v != 0 below the threshold");
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(zero_rates_give_zero_vector) {
  for (int n : {1, 3, 14, 20}) {
    const std::vector<double> qd(n, 0.0);
    for (PssForm f : kForms) {
      for (double eps : {1e-2, 1e-8, 1.0}) {
        bool active = true;
        const Eigen::VectorXd v = evalV(f, eps, qd, &active);
        BOOST_TEST(!active);
        BOOST_TEST(v.allFinite());
        BOOST_TEST(v.isZero(0.0), "form " << toString(f) << " n " << n << " eps " << eps);
      }
    }
    // Tiny, non-zero rates: still finite (no overflow of 1/|q̇|²).
    const std::vector<double> tiny(n, 1e-300);
    for (PssForm f : kForms) BOOST_TEST(evalV(f, 1e-2, tiny, nullptr).allFinite());
  }
}

BOOST_AUTO_TEST_CASE(min_norm_never_larger_than_paper) {
  const std::uint64_t seed = testSeed() + 3;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> nd(1, 30);
  std::uniform_real_distribution<double> logamp(-3, 1);
  int compared = 0;
  for (int k = 0; k < 5000; ++k) {
    const int n = nd(rng);
    const double eps = 1e-2;
    const auto qd = randomRates(rng, n, std::pow(10.0, logamp(rng)));
    bool a_paper = false, a_mn = false;
    const Eigen::VectorXd vp = evalV(PssForm::paper, eps, qd, &a_paper);
    const Eigen::VectorXd vm = evalV(PssForm::min_norm, eps, qd, &a_mn);
    if (!(a_paper && a_mn)) continue;
    ++compared;
    BOOST_TEST(vm.norm() <= vp.norm() * (1 + 1e-14),
               "seed " << seed << " trial " << k << ": |v_min-norm| = " << vm.norm()
                       << " > |v_paper| = " << vp.norm());
  }
  BOOST_TEST(compared > 1000, "seed " << seed << ": only " << compared << " comparisons");
}

BOOST_AUTO_TEST_CASE(budget_bounds_every_joint) {
  const std::uint64_t seed = testSeed() + 4;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> nd(1, 30);
  std::uniform_real_distribution<double> logamp(-3, 1), logb(-3, 2), logs(-2, 5);
  std::bernoulli_distribution neg(0.5);
  int bound = 0;
  for (int k = 0; k < 5000; ++k) {
    const int n = nd(rng);
    const double eps = 1e-2, budget = std::pow(10.0, logb(rng));
    const auto qd = randomRates(rng, n, std::pow(10.0, logamp(rng)));
    const double sigma = (neg(rng) ? -1 : 1) * std::pow(10.0, logs(rng));
    for (PssForm f : kForms) {
      const Eigen::VectorXd v = evalV(f, eps, qd, nullptr);
      const double S = pssSigmaBound(budget, v);
      const double vmax = v.cwiseAbs().maxCoeff();
      if (vmax == 0) {
        BOOST_TEST(std::isinf(S), "seed " << seed << " trial " << k << ": v = 0 but S finite");
        continue;
      }
      const double ref = budget / vmax;
      BOOST_TEST(S <= ref, "seed " << seed << " trial " << k);
      BOOST_TEST(S >= ref * (1 - 1e-15), "seed " << seed << " trial " << k << ": S = " << S
                                                   << " not the bound " << ref);
      const double sa = std::clamp(sigma, -S, S);
      if (sa != sigma) ++bound;
      for (int i = 0; i < n; ++i)
        BOOST_TEST(std::fabs(v[i] * sa) <= budget,
                   "seed " << seed << " trial " << k << " form " << toString(f) << " joint " << i
                           << ": |tau_pss| = " << std::fabs(v[i] * sa) << " > " << budget);
    }
  }
  BOOST_TEST(bound > 1000, "seed " << seed << ": the budget bound only " << bound << " times");
}

BOOST_AUTO_TEST_CASE(sigma_bound_off) {
  const Eigen::VectorXd v = Eigen::VectorXd::Constant(5, 2.0), z = Eigen::VectorXd::Zero(5);
  BOOST_TEST(std::isinf(pssSigmaBound(0.0, v)));
  BOOST_TEST(std::isinf(pssSigmaBound(1.0, z)));
  BOOST_TEST(pssSigmaBound(3.0, v) == 1.5);
  BOOST_TEST(pssSigmaBound(std::numeric_limits<double>::infinity(), v) > 1e300);
}

BOOST_AUTO_TEST_CASE(sigma_bound_is_exact_over_the_whole_range) {
  // The rounding loop is bounded (16 steps, then 0): across budgets and rates from
  // subnormal to near overflow, every bound it returns is met in floating point and is the
  // quotient to within 1e-15 (16 denormals where it is subnormal), so the bounded loop never
  // gives up where a bound exists.
  int cases = 0;
  for (int eb = -300; eb <= 300; eb += 7)
    for (int ev = -320; ev <= 300; ev += 11)
      for (double mb : {1.0, 1.1, 3.0, 7.7}) {
        const double budget = mb * std::pow(10.0, eb);
        const Eigen::VectorXd v = Eigen::VectorXd::Constant(3, 1.3 * std::pow(10.0, ev));
        if (!(v[0] > 0)) continue;
        const double S = pssSigmaBound(budget, v), ref = budget / v[0];
        ++cases;
        if (std::isinf(ref)) {
          BOOST_TEST(S * v[0] <= budget, "budget " << budget << " v " << v[0]);
          continue;
        }
        BOOST_TEST(S * v[0] <= budget, "budget " << budget << " v " << v[0] << ": S " << S);
        // A subnormal quotient has fewer digits: there each step down is a whole
        // denormal, and the bound is met within the loop's 16 of them.
        const double slack = ref < std::numeric_limits<double>::min()
                                 ? 16 * std::numeric_limits<double>::denorm_min()
                                 : 0.0;
        BOOST_TEST(S >= ref * (1 - 1e-15) - slack, "budget " << budget << " v " << v[0] << ": S "
                                                             << S << " not the bound " << ref);
      }
  BOOST_TEST(cases > 10000);
}

BOOST_AUTO_TEST_CASE(regularized_is_continuous_at_threshold) {
  // Both branches of max(|q̇|², ε²) agree at |q̇| = ε: v is continuous there.
  const double eps = 1e-2;
  std::vector<double> qd = {3.0, -4.0};  // |q̇| = 5
  std::vector<double> lo = qd, hi = qd;
  for (double& x : lo) x *= eps / 5.0 * (1 - 1e-9);
  for (double& x : hi) x *= eps / 5.0 * (1 + 1e-9);
  const Eigen::VectorXd vl = evalV(PssForm::regularized, eps, lo, nullptr);
  const Eigen::VectorXd vh = evalV(PssForm::regularized, eps, hi, nullptr);
  BOOST_TEST((vl - vh).norm() <= 1e-8 * vh.norm());
}

BOOST_AUTO_TEST_CASE(names_round_trip) {
  for (PssForm f : kForms) BOOST_TEST((parsePssForm(toString(f)) == f));
  BOOST_TEST(std::string(toString(PssForm::min_norm)) == "min-norm");
  BOOST_TEST(!hasDeadBand(PssForm::regularized));
  BOOST_TEST(hasDeadBand(PssForm::paper));
  BOOST_TEST(hasDeadBand(PssForm::min_norm));
  try {
    parsePssForm("minnorm");
    BOOST_ERROR("parsePssForm accepted 'minnorm'");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    BOOST_TEST(what.find("minnorm") != std::string::npos, what);
    BOOST_TEST(what.find("regularized") != std::string::npos, what);
  }
}
