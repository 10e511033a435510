// Known-answer tests of verification/checks/checks.cpp on constructed samples, no simulation (the
// simulated ones are test_checks.cpp): the plausibility check against each of its
// criteria, with the sample and the amount by which it is violated known exactly, and the
// literal claims' deficit on a ledger whose excess is known.
#include <boost/test/unit_test.hpp>

#include <string>
#include <vector>

#include <walker/verification/checks/checks.hpp>
#include <walker/verification/checks/robustness.hpp>

#include <cmath>

using namespace walker;

namespace {

/// A still robot of two joints and two feet standing on the ground at z = 0: base at 0.1 m,
/// feet (radius 0.01 m) pressed 1 mm in, joints at 0 within [-1, 1].
verify::PlausibilityLimits limits() {
  verify::PlausibilityLimits L;
  L.known = true;
  L.standing_height = 0.1;
  L.bodies = {"base", "thigh", "shank"};
  L.joints = {"hip", "knee"};
  L.feet = {"left", "right"};
  L.lower = {-1, -1};
  L.upper = {1, 1};
  L.foot_radius = {0.01, 0.01};
  L.slide = 0.05;
  return L;
}

sim::Sample still(double t) {
  sim::Sample s;
  s.t = t;
  s.q = {0, 0};
  s.qdot = s.q_des = s.qdot_des = s.tau_pss = {0, 0};
  s.trunk_pos[2] = 0.1;
  s.body_pose = {0, 0, 0.1, 1, 0, 0, 0, 0, 0, 0.06, 1, 0, 0, 0, 0, 0, 0.03, 1, 0, 0, 0};
  s.foot_centre = {0.05, 0.05, 0.009, 0.05, -0.05, 0.009};
  s.foot_force = {0, 0, 5, 0, 0, 5};
  return s;
}

std::vector<sim::Sample> trajectory(int n, const std::function<void(sim::Sample&, int)>& change) {
  std::vector<sim::Sample> v;
  for (int i = 0; i < n; ++i) {
    v.push_back(still(0.01 * i));
    change(v.back(), i);
  }
  return v;
}

verify::CheckOptions options() {
  verify::CheckOptions o;
  o.law.id = control::LawId::pd;
  o.plausibility = limits();
  return o;
}

verify::CheckResult plausible(const std::vector<sim::Sample>& s) {
  return verify::runChecks(control::lawInfo(control::LawId::pd), s, options(), false, false)
      .plausible;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

BOOST_AUTO_TEST_CASE(a_robot_standing_still_is_plausible) {
  const verify::CheckResult c = plausible(trajectory(20, [](sim::Sample&, int) {}));
  BOOST_TEST(c.ran);
  BOOST_TEST(c.gating);
  BOOST_TEST(c.pass, c.detail);
}

BOOST_AUTO_TEST_CASE(each_criterion_fails_by_the_amount_it_is_violated) {
  struct Case {
    const char* what;
    std::function<void(sim::Sample&, int)> change;
    double worst, tol;
    std::string words;
  };
  const std::vector<Case> cases = {
      // The shank's origin 0.03 m below the ground from sample 10: 0.03 against the foot radius.
      {"a body through the floor", [](sim::Sample& s, int i) { if (i >= 10) s.body_pose[16] = -0.03; },
       0.03, 0.01, "body shank"},
      // The left foot's centre 0.004 m below the ground: sunk 0.014 against its radius.
      {"a foot sunk past its centre", [](sim::Sample& s, int i) { if (i == 5) s.foot_centre[2] = -0.004; },
       0.014, 0.01, "foot left sunk"},
      // The knee at 1.2 rad: 0.2 past its limit against 0.05.
      {"a joint past its limit", [](sim::Sample& s, int i) { if (i == 7) s.q[1] = 1.2; }, 0.2, 0.05,
       "joint knee"},
      // The base at 0.04 m (below half of 0.1) from sample 4 to the end, 0.15 s.
      {"the base collapsed", [](sim::Sample& s, int i) { if (i >= 4) s.trunk_pos[2] = 0.04; },
       0.15, 0.1, "the base at"},
      // The right foot dragged 0.008 m a sample while loaded: 0.152 m at sample 19.
      {"a foot sliding in stance",
       [](sim::Sample& s, int i) { s.foot_centre[3] += 0.008 * i; }, 0.152, 0.05, "foot right slid"},
  };
  for (const Case& c : cases) {
    BOOST_TEST_CONTEXT(c.what) {
      const verify::CheckResult r = plausible(trajectory(20, c.change));
      BOOST_TEST(!r.pass);
      BOOST_TEST(r.worst == c.worst, boost::test_tools::tolerance(1e-9));
      BOOST_TEST(r.tol == c.tol);
      BOOST_TEST(r.margin == (c.tol - c.worst) / c.tol, boost::test_tools::tolerance(1e-9));
      BOOST_TEST(contains(r.detail, c.words), r.detail);
    }
  }
}

BOOST_AUTO_TEST_CASE(what_a_falling_or_stepping_robot_does_is_not_flagged) {
  // The base low for less than the fall time (0.05 s of 0.1), a foot sliding while
  // unloaded (swing), a joint just inside its tolerance.
  BOOST_TEST(plausible(trajectory(20, [](sim::Sample& s, int i) {
               if (i >= 3 && i <= 7) s.trunk_pos[2] = 0.04;
             })).pass);
  BOOST_TEST(plausible(trajectory(20, [](sim::Sample& s, int i) {
               s.foot_force[5] = 0;
               s.foot_centre[3] += 0.02 * i;
             })).pass);
  BOOST_TEST(plausible(trajectory(20, [](sim::Sample& s, int) { s.q[0] = 1.049; })).pass);
  // A foot that lifts and lands again starts a new stance phase: 0.03 m each, below 0.05.
  BOOST_TEST(plausible(trajectory(20, [](sim::Sample& s, int i) {
               s.foot_centre[0] += 0.003 * (i % 10);
               if (i == 10) s.foot_force[2] = 0;
             })).pass);
}

BOOST_AUTO_TEST_CASE(without_limits_the_check_says_it_did_not_run) {
  verify::CheckOptions o = options();
  o.plausibility = {};
  const verify::CheckResult c =
      verify::runChecks(control::lawInfo(control::LawId::pd), trajectory(5, [](sim::Sample&, int) {}),
                        o, false, false)
          .plausible;
  BOOST_TEST(!c.ran);
  BOOST_TEST(contains(c.detail, "not run"), c.detail);
}

// The literal claims on a ledger whose excess is known: Q_excess (every instant at which Q
// rose faster than the claim allows) jumps to 0.05 J at the first, a middle or the last
// sample; the check fails by exactly that, there; and a claim exceeded by 1e-8 J holds with
// the margin its tolerance leaves.
BOOST_AUTO_TEST_CASE(the_literal_claims_fail_by_their_known_excess) {
  verify::CheckOptions o = options();
  o.accuracy = 1e-6;  // tolerance 10 x 1e-6 x 1 J
  for (control::LawId law : {control::LawId::eq2, control::LawId::eq8}) {
    o.law.id = law;
    o.law.gains = control::Gains::defaults(2);
    for (int jump : {1, 5, 9}) {
      BOOST_TEST_CONTEXT(control::toString(law) << ", excess from sample " << jump) {
        const auto s = trajectory(10, [&](sim::Sample& x, int i) {
          if (i >= jump) x.ledger.Q_excess = 0.05;
        });
        const verify::TrialChecks c = verify::runChecks(control::lawInfo(law), s, o, false, false);
        const verify::CheckResult& lit =
            law == control::LawId::eq2 ? c.passivity_literal : c.lyapunov_literal;
        BOOST_TEST(!lit.pass);
        BOOST_TEST(lit.worst == 0.05);
        BOOST_TEST(lit.t_worst == s[jump].t);
        BOOST_TEST(c.literal_deficit == 0.05);
        BOOST_TEST(lit.margin == (1e-5 - 0.05) / 1e-5, boost::test_tools::tolerance(1e-9));
      }
    }
    const auto held = trajectory(10, [](sim::Sample& x, int i) { x.ledger.Q_excess = 1e-9 * i; });
    const verify::TrialChecks c = verify::runChecks(control::lawInfo(law), held, o, false, false);
    const verify::CheckResult& lit =
        law == control::LawId::eq2 ? c.passivity_literal : c.lyapunov_literal;
    BOOST_TEST(lit.pass);
    BOOST_TEST(lit.margin == (1e-5 - 9e-9) / 1e-5, boost::test_tools::tolerance(1e-9));
    BOOST_TEST(c.literal_deficit == 9e-9, boost::test_tools::tolerance(1e-12));
  }
}

// The accounted claims on a ledger whose shortfall is known.  Passivity: ΔQ ≤ W_c + Π +
// W_stop, the storage rising by 0.05 J more than its supply from the first, a middle or the
// last sample on; Lyapunov: V - Π - W_stop [- W_rot] [- U⁺] non-increasing between
// consecutive samples, V jumping by 0.05 J over one interval.  Each fails by exactly the
// jump, there; a shortfall of 4e-6 J holds with the margin (1e-5 - 4e-6)/1e-5 = 0.6 its
// tolerance leaves; and a rise the claim's own terms pay for holds.
BOOST_AUTO_TEST_CASE(the_accounted_claims_fail_by_their_known_shortfall) {
  verify::CheckOptions o = options();
  o.accuracy = 1e-6;  // tolerance 10 x 1e-6 x 1 J
  for (control::LawId law : {control::LawId::eq2, control::LawId::eq8}) {
    o.law.id = law;
    o.law.gains = control::Gains::defaults(2);
    const bool passivity = law == control::LawId::eq2;
    auto accounted = [&](const verify::TrialChecks& c) {
      return passivity ? c.passivity_accounted : c.lyapunov_accounted;
    };
    for (int jump : {1, 5, 9}) {
      BOOST_TEST_CONTEXT(control::toString(law) << ", storage up 0.05 J from sample " << jump) {
        // W_c pays for 0.01 J of it, Π for 0.01 J (passivity: the supply; Lyapunov: Π only).
        const auto s = trajectory(10, [&](sim::Sample& x, int i) {
          if (i < jump) return;
          x.kinetic_energy = passivity ? 0.07 : 0.06;
          x.ledger.W_c = passivity ? 0.01 : 0;
          x.ledger.Pi = 0.01;
        });
        const verify::CheckResult r =
            accounted(verify::runChecks(control::lawInfo(law), s, o, false, false));
        BOOST_TEST(r.ran);
        BOOST_TEST(r.gating);
        BOOST_TEST(!r.pass);
        BOOST_TEST(r.worst == 0.05, boost::test_tools::tolerance(1e-12));
        BOOST_TEST(r.t_worst == s[jump].t);
        BOOST_TEST(r.margin == (1e-5 - 0.05) / 1e-5, boost::test_tools::tolerance(1e-9));
      }
    }
    BOOST_TEST_CONTEXT(control::toString(law) << ", a shortfall within the tolerance") {
      const auto s = trajectory(10, [](sim::Sample& x, int i) { if (i >= 5) x.kinetic_energy = 4e-6; });
      const verify::CheckResult r =
          accounted(verify::runChecks(control::lawInfo(law), s, o, false, false));
      BOOST_TEST(r.pass);
      BOOST_TEST(r.worst == 4e-6, boost::test_tools::tolerance(1e-9));
      BOOST_TEST(r.margin == 0.6, boost::test_tools::tolerance(1e-9));
    }
  }
  // (36): a rise of V that U⁺ and W_rot pay for holds; the same rise with U⁺ unbooked fails
  // by the part U⁺ paid.
  o.law.id = control::LawId::eq36;
  o.law.gains = control::Gains::defaults(2);
  o.law.pss.budget = 1.0;
  for (bool booked : {true, false}) {
    BOOST_TEST_CONTEXT("eq36, U+ " << (booked ? "booked" : "not booked")) {
      const auto s = trajectory(10, [&](sim::Sample& x, int i) {
        if (i < 4) return;
        x.kinetic_energy = 0.03;
        x.ledger.W_rot = 0.01;
        x.ledger.U_plus = booked ? 0.02 : 0;
        x.ledger.U = x.ledger.U_plus;
      });
      const verify::CheckResult r =
          verify::runChecks(control::lawInfo(control::LawId::eq36), s, o, false, false)
              .lyapunov_accounted;
      BOOST_TEST(r.pass == booked);
      if (!booked) {
        BOOST_TEST(r.worst == 0.02, boost::test_tools::tolerance(1e-12));
        BOOST_TEST(r.t_worst == s[4].t);
      }
    }
  }
}

// Robustness (verification/checks/robustness.hpp, docs/theory.md section 5.6) on constructed
// ledgers: the literal claim's is its margin, tolerance minus the known excess in units of
// the tolerance; the accounted claim's likewise for a known shortfall of the supply; GAS's
// the least of the final |e|∞ and |u| against their bounds and V's decay.
BOOST_AUTO_TEST_CASE(robustness_is_the_margin_by_which_each_claim_held) {
  verify::CheckOptions o = options();
  o.accuracy = 1e-6;  // tolerance 10 x 1e-6 x 1 J
  o.law.id = control::LawId::eq2;
  o.law.gains = control::Gains::defaults(2);
  const auto failed = trajectory(10, [](sim::Sample& x, int i) {
    if (i >= 4) x.ledger.Q_excess = 0.05;  // the literal claim exceeded by 0.05 J
    if (i >= 6) x.ledger.Pi = -0.02;       // the accounted supply short by 0.02 J
  });
  verify::TrialChecks c = verify::runChecks(control::lawInfo(control::LawId::eq2), failed, o,
                                            false, false);
  verify::Robustness r = verify::robustnessOf(c, 0.02, 0, 0.05, false, 0, 0);
  BOOST_TEST(r.literal == (1e-5 - 0.05) / 1e-5, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(r.accounted == (1e-5 - 0.02) / 1e-5, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(std::isnan(r.gas));  // (2) claims passivity, not GAS
  const auto held = trajectory(10, [](sim::Sample& x, int i) { x.ledger.Q_excess = 1e-6 * i; });
  c = verify::runChecks(control::lawInfo(control::LawId::eq2), held, o, false, false);
  r = verify::robustnessOf(c, 0.02, 0, 0.05, false, 0, 0);
  BOOST_TEST(r.literal == (1e-5 - 9e-6) / 1e-5, boost::test_tools::tolerance(1e-9));  // 0.1
  BOOST_TEST(r.accounted == 1.0);  // ΔQ = 0 against a supply of 0: the whole tolerance

  // GAS: a regulation law ending at |e|∞ = 0.015 rad (bound 0.02), |u| = 0.01 (bound 0.05).
  o.law.id = control::LawId::eq8;
  for (double e_end : {0.015, 0.025}) {
    BOOST_TEST_CONTEXT("|e| at the end " << e_end) {
      const auto s = trajectory(50, [&](sim::Sample& x, int i) {
        x.e_inf = i == 49 ? e_end : 0.1;
        x.u_norm = 0.01;
      });
      c = verify::runChecks(control::lawInfo(control::LawId::eq8), s, o, false, false);
      r = verify::robustnessOf(c, 0.02, s.back().u_norm, 0.05, false, 0, 0);
      BOOST_TEST(r.gas == (0.02 - e_end) / 0.02, boost::test_tools::tolerance(1e-12));
      BOOST_TEST((r.gas > 0) == c.gas.converged);
    }
  }
}

BOOST_AUTO_TEST_CASE(gas_robustness_takes_the_least_of_its_terms) {
  using verify::gasRobustness;
  auto close = boost::test_tools::tolerance(1e-12);
  BOOST_TEST(gasRobustness(0.01, 0.02, 0.04, 0.05, false, 0, 0) == 0.2, close);  // |u|
  BOOST_TEST(gasRobustness(0.01, 0.02, 0.04, 0.05, true, 0, 0) == 0.5, close);   // tracking: |e|
  BOOST_TEST(gasRobustness(0.01, 0.02, 0.0, 0.05, false, 1.0, 0.9) == 0.1, close);  // V fell 10 %
  BOOST_TEST(gasRobustness(0.01, 0.02, 0.0, 0.05, false, 1.0, 1.5) == -0.5, close); // V grew
  BOOST_TEST(gasRobustness(0.03, 0.02, 0.0, 0.05, false, 1.0, 0.0) == -0.5, close); // |e| out
  BOOST_TEST(std::isinf(gasRobustness(std::nan(""), 0.02, 0, 0.05, false, 1, 0)));
  BOOST_TEST(gasRobustness(std::nan(""), 0.02, 0, 0.05, false, 1, 0) < 0);
}
