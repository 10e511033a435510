// Tests of controller/reference.cpp, the desired trajectories q_d(t), q̇_d(t): each
// q̇_d is the time derivative of its q_d (against a central difference), the sinusoids
// take their extreme values where the sine does, a Blend is exactly A before it and B
// after it, continuous in q_d and q̇_d at both ends, the average of A and B at its middle;
// a Blend of Blends composes; evaluation allocates nothing, and one Blend evaluated from
// several threads at once gives each thread its own answer (it holds no scratch state).
#include <boost/test/unit_test.hpp>

#include <atomic>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include <walker/core/constants.hpp>
#include <walker/controller/reference.hpp>

#include "support/alloc_count.hpp"

using namespace walker;
using control::Blend;
using control::Reference;
using control::SetPoint;
using control::Sinusoids;
using Eigen::VectorXd;

namespace {

constexpr int kN = 5;

VectorXd vec(std::initializer_list<double> v) {
  VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double a : v) x[i++] = a;
  return x;
}

std::shared_ptr<const Sinusoids> sinusoids() {
  return std::make_shared<Sinusoids>(vec({0.1, -0.2, 0.3, 0, 1}), vec({0.05, 0.1, 0, 0.2, 0.01}),
                                     vec({0.5, 1, 2, 0.25, 3}), vec({0, 1, 2, 3, -1}));
}

std::shared_ptr<const SetPoint> setPoint() {
  return std::make_shared<SetPoint>(vec({0.4, 0.3, -0.1, 0.2, 0.9}));
}

struct Value {
  VectorXd q, qd;
};

Value at(const Reference& r, double t) {
  Value v{VectorXd(r.jointCount()), VectorXd(r.jointCount())};
  r.evaluate(t, v.q, v.qd);
  return v;
}

/// max_k |q̇_d,k(t) - (q_d,k(t + h) - q_d,k(t - h)) / 2h|, h = 1e-6 s: the rounding of the
/// difference (about 1e-16 / 1e-6) and its truncation (h² q⃛ / 6) are both near 1e-10.
double derivativeError(const Reference& r, double t) {
  const double h = 1e-6;
  const Value v = at(r, t), plus = at(r, t + h), minus = at(r, t - h);
  return (v.qd - (plus.q - minus.q) / (2 * h)).cwiseAbs().maxCoeff();
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_set_point_is_constant_and_at_rest) {
  const auto p = setPoint();
  BOOST_TEST(p->jointCount() == kN);
  for (double t : {0.0, 1.0, 1e6}) {
    const Value v = at(*p, t);
    BOOST_TEST(v.q == vec({0.4, 0.3, -0.1, 0.2, 0.9}));
    BOOST_TEST(v.qd.isZero(0.0));
  }
}

BOOST_AUTO_TEST_CASE(sinusoids_peak_where_the_sine_does_and_their_rate_is_the_derivative) {
  const auto r = sinusoids();
  // Joint 1 (a = 0.1, f = 1 Hz, φ = 1): q = q0 + a where 2π t + 1 = π/2, q = q0 at
  // 2π t + 1 = π, where q̇ = -2π a.
  const double t_peak = (kPi / 2 - 1) / (2 * kPi), t_zero = (kPi - 1) / (2 * kPi);
  BOOST_TEST(at(*r, t_peak).q[1] == -0.2 + 0.1, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(std::abs(at(*r, t_peak).qd[1]) < 1e-15);
  BOOST_TEST(at(*r, t_zero).q[1] == -0.2, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(at(*r, t_zero).qd[1] == -2 * kPi * 0.1, boost::test_tools::tolerance(1e-14));
  // A joint of amplitude 0 stays at q0.
  BOOST_TEST(at(*r, 0.7).q[2] == 0.3);
  BOOST_TEST(at(*r, 0.7).qd[2] == 0.0);
  for (double t : {0.0, 0.13, 0.5, 2.7}) BOOST_TEST(derivativeError(*r, t) < 1e-8, "t = " << t);
}

BOOST_AUTO_TEST_CASE(a_blend_is_a_before_b_after_and_their_mean_halfway) {
  const auto a = sinusoids();
  const auto b = setPoint();
  const double t0 = 0.4, T = 0.8;
  const Blend blend(a, b, t0, T);
  BOOST_TEST(blend.jointCount() == kN);
  for (double t : {0.0, 0.2, t0}) {
    BOOST_TEST(at(blend, t).q == at(*a, t).q, "t = " << t);
    BOOST_TEST(at(blend, t).qd == at(*a, t).qd, "t = " << t);
  }
  for (double t : {t0 + T, 1.5, 10.0}) {
    BOOST_TEST(at(blend, t).q == at(*b, t).q, "t = " << t);
    BOOST_TEST(at(blend, t).qd == at(*b, t).qd, "t = " << t);
  }
  // Halfway the smoothstep is 1/2 and its rate 3 / (2 T): q = (q_A + q_B) / 2,
  // q̇ = (q̇_A + q̇_B) / 2 + 3 / (2 T) (q_B - q_A).
  const double tm = t0 + T / 2;
  const Value m = at(blend, tm), va = at(*a, tm), vb = at(*b, tm);
  const VectorXd q_mid = (va.q + vb.q) / 2, qd_mid = (va.qd + vb.qd) / 2 + 1.5 / T * (vb.q - va.q);
  BOOST_TEST((m.q - q_mid).cwiseAbs().maxCoeff() < 1e-15);
  BOOST_TEST((m.qd - qd_mid).cwiseAbs().maxCoeff() < 1e-14);
}

// C1: q_d and q̇_d meet A's at t0 and B's at t0 + T from inside the blend, and inside it
// q̇_d is the derivative of q_d (the blend's own term ṡ (q_B - q_A) included).
BOOST_AUTO_TEST_CASE(a_blend_is_continuously_differentiable) {
  const auto a = sinusoids();
  const auto b = std::make_shared<Sinusoids>(vec({0.2, 0.1, 0, -0.3, 0.5}), vec({0.1, 0, 0.05, 0.1, 0.02}),
                                             vec({0.3, 1, 1.5, 2, 0.5}), vec({1, 0, 0, 2, 0}));
  const double t0 = 1.0, T = 0.5, d = 1e-9;
  const Blend blend(a, b, t0, T);
  BOOST_TEST((at(blend, t0 + d).q - at(*a, t0).q).cwiseAbs().maxCoeff() < 1e-8);
  BOOST_TEST((at(blend, t0 + d).qd - at(*a, t0).qd).cwiseAbs().maxCoeff() < 1e-7);
  BOOST_TEST((at(blend, t0 + T - d).q - at(*b, t0 + T).q).cwiseAbs().maxCoeff() < 1e-8);
  BOOST_TEST((at(blend, t0 + T - d).qd - at(*b, t0 + T).qd).cwiseAbs().maxCoeff() < 1e-7);
  for (double t : {t0 + 0.01, t0 + 0.1, t0 + 0.25, t0 + 0.37, t0 + 0.49})
    BOOST_TEST(derivativeError(blend, t) < 1e-8, "t = " << t);
}

// A blend into a blend (two reconfigurations in a row) is a Reference like any other.
BOOST_AUTO_TEST_CASE(blends_compose) {
  const auto a = setPoint();
  const auto b = sinusoids();
  const auto c = std::make_shared<SetPoint>(vec({0, 0, 0, 0, 0}));
  const auto ab = std::make_shared<Blend>(a, b, 0.0, 1.0);
  const Blend abc(ab, c, 0.5, 1.0);
  BOOST_TEST(at(abc, 0.25).q == at(*ab, 0.25).q);
  BOOST_TEST(at(abc, 2.0).q == at(*c, 2.0).q);
  for (double t : {0.6, 0.9, 1.2}) BOOST_TEST(derivativeError(abc, t) < 1e-8, "t = " << t);
}

BOOST_AUTO_TEST_CASE(evaluation_allocates_nothing) {
  const auto a = sinusoids();
  const auto b = setPoint();
  const Blend blend(std::make_shared<Blend>(a, b, 0.0, 1.0), a, 0.5, 1.0);
  VectorXd q(kN), qd(kN);
  BOOST_TEST_REQUIRE(testing::alloc_count::mallocInterposed());
  testing::alloc_count::Scope scope;
  for (double t = 0; t < 2; t += 0.01) {
    blend.evaluate(t, q, qd);
    a->evaluate(t, q, qd);
    b->evaluate(t, q, qd);
  }
  BOOST_TEST(scope.allocations() == 0);
}

// One Blend, four threads, each at its own times, all inside the blend: each gets what a
// lone evaluation gives (a Blend with shared scratch vectors would mix the threads' B
// values).
BOOST_AUTO_TEST_CASE(one_blend_serves_several_threads_at_once) {
  const auto a = sinusoids();
  const auto b = std::make_shared<Sinusoids>(vec({1, 1, 1, 1, 1}), vec({0.3, 0.3, 0.3, 0.3, 0.3}),
                                             vec({7, 5, 3, 2, 1}), vec({0, 0, 0, 0, 0}));
  const Blend blend(a, b, 0.0, 100.0);
  constexpr int kThreads = 4, kSteps = 200000;
  std::vector<double> worst(kThreads, 0.0);
  std::vector<std::thread> threads;
  std::atomic<int> started{0};
  for (int k = 0; k < kThreads; ++k)
    threads.emplace_back([&, k] {
      VectorXd q(kN), qd(kN);
      ++started;
      while (started < kThreads) std::this_thread::yield();  // all at once
      for (int i = 0; i < kSteps; ++i) {
        const double t = 1 + 20 * k + 1e-4 * i;
        blend.evaluate(t, q, qd);
        // The blend at t from its parts: s = x²(3 - 2x), x = t / 100.
        VectorXd qa(kN), qda(kN), qb(kN), qdb(kN);
        a->evaluate(t, qa, qda);
        b->evaluate(t, qb, qdb);
        const double x = t / 100, s = x * x * (3 - 2 * x);
        worst[k] = std::max(worst[k], (q - ((1 - s) * qa + s * qb)).cwiseAbs().maxCoeff());
      }
    });
  for (std::thread& t : threads) t.join();
  for (int k = 0; k < kThreads; ++k) BOOST_TEST(worst[k] < 1e-14, "thread " << k << ": off by " << worst[k]);
}

BOOST_AUTO_TEST_CASE(bad_blends_and_sinusoids_are_refused) {
  const auto a = setPoint();
  const auto three = std::make_shared<SetPoint>(vec({0, 0, 0}));
  const auto message = [](auto make) -> std::string {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "accepted";
  };
  BOOST_TEST(message([&] { Blend(a, nullptr, 0, 1); }) == "Blend: a reference is missing");
  BOOST_TEST(message([&] { Blend(a, three, 0, 1); }) == "Blend: the references have 5 and 3 joints");
  BOOST_TEST(message([&] { Blend(a, a, 0, 0); }).rfind("Blend: duration 0", 0) == 0);
  BOOST_TEST(message([&] { Blend(a, a, 0, INFINITY); }).rfind("Blend: duration inf", 0) == 0);
  BOOST_TEST(message([&] { Blend(a, a, NAN, 1); }) != "accepted");
  const auto big = std::make_shared<SetPoint>(VectorXd::Zero(Blend::kMaxJoints + 1));
  BOOST_TEST(message([&] { Blend(big, big, 0, 1); }) == "Blend: 257 joints: at most 256");
  const auto atMost = std::make_shared<SetPoint>(VectorXd::Constant(Blend::kMaxJoints, 0.5));
  BOOST_TEST(at(Blend(atMost, atMost, 0, 1), 0.5).q == VectorXd::Constant(Blend::kMaxJoints, 0.5));
  BOOST_TEST(message([] { Sinusoids(vec({0, 0}), vec({1}), vec({1, 1}), vec({0, 0})); }) ==
             "Sinusoids: sizes of q0 (2), amplitude (1), frequency (2) and phase (2) differ");
}
