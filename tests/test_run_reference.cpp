// Tests of model/reconfigure.cpp (the --reconfigure FROM:TO@Ts parser, the same-robot
// check) and verification/simulation/run_reference.cpp (a run's reference: posture, crawl, blend).
#include <boost/test/unit_test.hpp>

#include <stdexcept>
#include <string>

#include <walker/model/reconfigure.hpp>
#include <walker/verification/simulation/run_reference.hpp>

using namespace walker;

namespace {

std::string refusal(const std::string& s) {
  try {
    model::parseReconfiguration(s);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

Eigen::VectorXd qd(const control::Reference& r, double t) {
  Eigen::VectorXd q(r.jointCount()), v(r.jointCount());
  r.evaluate(t, q, v);
  return q;
}

}  // namespace

BOOST_AUTO_TEST_CASE(reconfigure_parses_from_to_and_time) {
  const model::Reconfiguration r = model::parseReconfiguration("mammal:arachnid@5s");
  BOOST_TEST(r.from == "mammal");
  BOOST_TEST(r.to == "arachnid");
  BOOST_TEST(r.t0 == 5.0);
  BOOST_TEST(model::parseReconfiguration("a.json:b.json@2.5").t0 == 2.5);
  BOOST_TEST(model::parseReconfiguration("a:b@0").t0 == 0.0);
}

BOOST_AUTO_TEST_CASE(reconfigure_refuses_other_shapes_naming_the_value) {
  for (const char* bad : {"mammal", "mammal:arachnid", "a:b@", "a:b@-1", ":b@1", "a:@1", "a@1:b",
                          "a:b@1x", "a:b@nan", "a:b@1ss"}) {
    const std::string what = refusal(bad);
    BOOST_TEST(what == "--reconfigure '" + std::string(bad) +
                           "': expected FROM:TO@Ts, e.g. mammal:arachnid@5s");
  }
}

BOOST_AUTO_TEST_CASE(same_robot_means_the_same_joints) {
  const model::Reconfiguration r{"mammal", "arachnid", 1};
  model::requireSameRobot(r, model::preset("mammal"), model::preset("arachnid"));
  const model::Reconfiguration six{"arachnid", "six", 1};
  try {
    model::requireSameRobot(six, model::preset("arachnid"),
                            model::withLegCount(model::preset("arachnid"), 6));
    BOOST_FAIL("a six-legged walker passed for the quadruped");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(std::string(e.what()) ==
               "--reconfigure: six and arachnid are not the same robot (their joints differ)");
  }
}

BOOST_AUTO_TEST_CASE(the_reference_is_the_posture_or_the_crawl) {
  const model::Morphology m = model::preset("arachnid");
  const Eigen::Map<const Eigen::VectorXd> posture(m.posture.data(), m.jointCount());
  const auto hold = verify::referenceFor(m, std::nullopt, {});
  BOOST_TEST(hold->jointCount() == m.jointCount());
  BOOST_TEST(qd(*hold, 3.0) == posture);
  const auto crawl = verify::referenceFor(m, verify::Gait::crawl, {});
  BOOST_TEST(dynamic_cast<const control::CrawlGait*>(crawl.get()) != nullptr);
  BOOST_TEST(qd(*crawl, 0.0).isApprox(posture, 1e-12));  // the fade-in starts at the posture
  BOOST_TEST(!qd(*crawl, 2.0).isApprox(posture, 1e-6));
}

BOOST_AUTO_TEST_CASE(a_reconfiguration_blends_from_one_posture_into_the_other) {
  const model::Morphology from = model::preset("mammal"), to = model::preset("arachnid");
  verify::ReferenceSpec spec;
  spec.reconfigure = model::Reconfiguration{"mammal", "arachnid", 1.0};
  spec.blend_duration = 2.0;
  const auto ref = verify::runReference(from, spec);
  const Eigen::Map<const Eigen::VectorXd> q_from(from.posture.data(), from.jointCount());
  const Eigen::Map<const Eigen::VectorXd> q_to(to.posture.data(), to.jointCount());
  BOOST_TEST(qd(*ref, 0.5).isApprox(q_from, 1e-12));
  BOOST_TEST(qd(*ref, 3.5).isApprox(q_to, 1e-12));
  BOOST_TEST(qd(*ref, 2.0).isApprox(0.5 * (q_from + q_to), 1e-12));  // the smoothstep's middle
  spec.reconfigure = model::Reconfiguration{"arachnid", "no-such-preset.json", 1.0};
  BOOST_CHECK_THROW(verify::runReference(to, spec), std::exception);
}

BOOST_AUTO_TEST_CASE(gait_names) {
  BOOST_TEST((enumParse<verify::Gait>("crawl") == verify::Gait::crawl));
  BOOST_CHECK_EXCEPTION(enumParse<verify::Gait>("trot"), std::invalid_argument,
                        [](const std::invalid_argument& e) {
                          return std::string(e.what()) == "gait 'trot': expected crawl";
                        });
}
