// Tests that verification/runner/falsify_search.hpp searches: on a small Simbody system with a
// known, narrow failure region, a hanging chain of four pins whose claim "the tip never
// rises above h" fails only when every joint starts near the same end of its range and
// moves on outward (a corner of the 8-dimensional box of starts), the search finds a
// violation within its budget where random sampling with the same budget and seed does
// not; a claim that holds everywhere gives a positive worst robustness; a gating failure
// is never the worst; and bad boxes and budgets are refused.  Seeded and deterministic.
#include <boost/test/unit_test.hpp>

#include <cmath>

#include <Simbody.h>

#include <walker/verification/runner/falsify_search.hpp>

using namespace walker;

namespace {

constexpr int kLinks = 4;
constexpr double kLength = 0.1;  // [m] per link

/// A chain of four 0.1 m, 0.1 kg links on pins about y, hanging from the ground, damped
/// (2 mN m s/rad per joint).  Each run integrates 0.3 s and returns the tip's highest z.
struct Chain {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::Force::Gravity gravity{forces, matter, -SimTK::ZAxis, 9.81};
  SimTK::MobilizedBody tip;
  Chain() {
    const SimTK::Rotation pin_y(-SimTK::Pi / 2, SimTK::XAxis);
    SimTK::Body::Rigid link(
        SimTK::MassProperties(0.1, SimTK::Vec3(0, 0, -kLength / 2),
                              SimTK::UnitInertia::cylinderAlongZ(0.005, kLength / 2)
                                  .shiftFromCentroid(SimTK::Vec3(0, 0, kLength / 2))));
    SimTK::MobilizedBody parent = matter.Ground();
    for (int i = 0; i < kLinks; ++i) {
      const SimTK::Vec3 at = i == 0 ? SimTK::Vec3(0) : SimTK::Vec3(0, 0, -kLength);
      SimTK::MobilizedBody::Pin pin(parent, SimTK::Transform(pin_y, at), link,
                                    SimTK::Transform(pin_y));
      SimTK::Force::MobilityLinearDamper(forces, pin, SimTK::MobilizerUIndex(0), 0.002);
      parent = pin;
    }
    tip = parent;
    system.realizeTopology();
  }
  double highestTip(const std::vector<double>& x) const {
    SimTK::State s = system.getDefaultState();
    for (int i = 0; i < kLinks; ++i) {
      s.updQ()[i] = x[static_cast<std::size_t>(i)];
      s.updU()[i] = x[static_cast<std::size_t>(kLinks + i)];
    }
    SimTK::RungeKuttaMersonIntegrator integ(system);
    integ.setAccuracy(1e-5);
    SimTK::TimeStepper ts(system, integ);
    ts.initialize(s);
    double top = -1e9;
    for (double t = 0; t <= 0.3 + 1e-12; t += 0.005) {
      while (integ.getTime() < t) ts.stepTo(t);
      const SimTK::State& now = integ.getState();
      system.realize(now, SimTK::Stage::Position);
      top = std::max(top, tip.findStationLocationInGround(now, SimTK::Vec3(0, 0, -kLength))[2]);
    }
    return top;
  }
};

/// One System per thread: a Simbody System is not thread-safe (random sampling runs the
/// objective on several threads).
const Chain& chain() {
  thread_local const Chain c;
  return c;
}

/// Joints within ±0.6 rad of hanging, rates within ±2 rad/s.
verify::SearchBox box() {
  verify::SearchBox b;
  for (int i = 0; i < 2 * kLinks; ++i) {
    b.names.push_back((i < kLinks ? "q" : "u") + std::to_string(i % kLinks));
    b.lo.push_back(i < kLinks ? -0.6 : -2.0);
    b.hi.push_back(i < kLinks ? 0.6 : 2.0);
  }
  return b;
}

/// The claim "the tip stays below h", its robustness (h - highest tip z) / link length.
verify::Objective tipBelow(double h) {
  return [h](const std::vector<double>& x) {
    verify::Evaluation e;
    e.robustness = (h - chain().highestTip(x)) / kLength;
    e.gating_passed = true;
    return e;
  };
}

// The tip's highest point over the box is at its corners (every joint at +0.6 rad moving
// on at +2 rad/s, or the mirror image): +0.061 m (measured below), where hanging still it
// is at -0.4 m and halfway to the corner below -0.07 m.  h = -0.07 m fails only near
// those two corners.
constexpr double kNarrow = -0.07;

}  // namespace

BOOST_AUTO_TEST_CASE(the_failure_region_is_a_narrow_corner) {
  std::vector<double> corner(8, 0.6);
  for (int i = kLinks; i < 2 * kLinks; ++i) corner[static_cast<std::size_t>(i)] = 2.0;
  const double top = chain().highestTip(corner);
  BOOST_TEST_MESSAGE("highest tip from the corner: " << top << " m");
  BOOST_TEST(top > kNarrow + 0.01);  // the corner violates h by more than 1 cm
  std::vector<double> middle(8, 0.0);
  BOOST_TEST(chain().highestTip(middle) < -0.39);  // hanging still: far below
  // Halfway to the corner the claim holds.
  std::vector<double> half = corner;
  for (double& v : half) v /= 2;
  BOOST_TEST(chain().highestTip(half) < kNarrow);
}

BOOST_AUTO_TEST_CASE(the_search_finds_what_random_sampling_at_its_budget_misses) {
  verify::SearchOptions o;
  o.budget = 150;
  o.seed = 7;
  const verify::SearchResult found = verify::search(box(), tipBelow(kNarrow), o);
  const verify::SearchResult random =
      verify::randomSampling(box(), tipBelow(kNarrow), o.budget, o.seed, 1);
  BOOST_TEST_MESSAGE("search: worst " << found.worst() << ", first violation at "
                                      << found.first_violation << "; random: worst "
                                      << random.worst());
  BOOST_TEST(static_cast<int>(found.evaluations.size()) <= o.budget);
  BOOST_TEST(random.evaluations.size() == static_cast<std::size_t>(o.budget));
  BOOST_TEST(found.worst() < 0);
  BOOST_TEST(found.first_violation >= 0);
  BOOST_TEST(random.worst() > 0);
  BOOST_TEST(random.first_violation == -1);
  // The curve is the running minimum, and the worst point is where it ends.
  for (std::size_t i = 1; i < found.best_so_far.size(); ++i)
    BOOST_TEST(found.best_so_far[i] <= found.best_so_far[i - 1]);
  BOOST_TEST(found.evaluations[static_cast<std::size_t>(found.best)].e.robustness == found.worst());
  // Deterministic: the same seed, the same search.
  const verify::SearchResult again = verify::search(box(), tipBelow(kNarrow), o);
  BOOST_TEST(again.worst() == found.worst());
  BOOST_TEST(again.best == found.best);
  // Random sampling does not depend on its threads.
  const verify::SearchResult threaded =
      verify::randomSampling(box(), tipBelow(kNarrow), o.budget, o.seed, 3);
  BOOST_TEST(threaded.worst() == random.worst());
  BOOST_TEST(threaded.best == random.best);
}

BOOST_AUTO_TEST_CASE(a_claim_that_holds_everywhere_has_a_positive_worst) {
  verify::SearchOptions o;
  o.budget = 60;
  o.seed = 7;
  // The tip cannot rise above the pivot minus what the box allows: h = 0 always holds.
  const verify::SearchResult found = verify::search(box(), tipBelow(0.0), o);
  BOOST_TEST(found.worst() > 0);
  BOOST_TEST(found.first_violation == -1);
}

BOOST_AUTO_TEST_CASE(a_gating_failure_is_never_the_worst) {
  // Every point with q0 > 0.3 "fails gating" with a very negative robustness: the search
  // must record it as a gating failure and report the worst of the others.
  verify::Objective f = [](const std::vector<double>& x) {
    verify::Evaluation e;
    e.gating_passed = x[0] <= 0.3;
    e.robustness = e.gating_passed ? 1.0 + x[1] : -1e6;
    if (!e.gating_passed) e.note = "physics: made up";
    return e;
  };
  verify::SearchOptions o;
  o.budget = 80;
  const verify::SearchResult r = verify::search(box(), f, o);
  BOOST_TEST(r.gating_failures > 0);
  BOOST_TEST(r.worst() >= 1.0 - 0.6);
  BOOST_TEST(r.evaluations[static_cast<std::size_t>(r.best)].e.gating_passed);
  const verify::SearchResult s = verify::randomSampling(box(), f, 80, 3, 2);
  BOOST_TEST(s.worst() >= 1.0 - 0.6);
}

BOOST_AUTO_TEST_CASE(bad_budgets_and_boxes_are_refused) {
  verify::SearchOptions o;
  o.budget = 0;
  auto says = [](const std::string& part) {
    return [part](const std::invalid_argument& e) {
      return std::string(e.what()).find(part) != std::string::npos;
    };
  };
  BOOST_CHECK_EXCEPTION(verify::search(box(), tipBelow(0), o), std::invalid_argument,
                        says("budget 0"));
  BOOST_CHECK_EXCEPTION(verify::randomSampling(box(), tipBelow(0), 0, 1, 1), std::invalid_argument,
                        says("budget 0"));
  verify::SearchBox bad = box();
  bad.lo[2] = 1;
  o.budget = 5;
  BOOST_CHECK_EXCEPTION(verify::search(bad, tipBelow(0), o), std::invalid_argument,
                        says("q2 has lo > hi"));
}
