// Tests of controller/law_table.cpp: a law registered at run time is refused when its
// registration is wrong, is evaluated through the table, runs in the host, and is
// verified by runChecks and runVerify with the checks that apply to it: its declared
// claim judges closure (a wrong declaration fails it), `claims` does not apply, the replay
// runs against its reference function (a wrong reference fails it) or, without one, does
// not run and says so.
#include <unistd.h>

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include <walker/controller/law_table.hpp>
#include <walker/controller/laws/law_file.hpp>
#include <walker/verification/checks/checks.hpp>
#include <walker/verification/runner/runner.hpp>
#include <walker/verification/simulation/simulation.hpp>

#include "support/tiny_suite.hpp"

using namespace walker;
namespace fs = std::filesystem;
using control::LawId;

namespace {

// The law under test: (22) with a_j drawn through the PSS, σ = m g ż_c - a_j.
void damped(const control::LawParams& p, const control::Measurement& m, const control::LawState&,
            control::Evaluation& out) {
  control::jointPd(p.gains, m, 1.0, out);
  out.a_j = out.e.cwiseAbs2().dot(p.gains.K_j);
  control::applyPss(p.pss, m.mgzdot() - out.a_j, m, out);
}

// Its reference, from the equation (regularized PSS: v = q̇ / max(|q̇|², ε²)).
control::ReferenceTorque dampedReference(const control::LawParams& p, const control::Measurement& m,
                                         const control::LawState&) {
  const Eigen::VectorXd e = m.q_des - m.q;
  const double a_j = (p.gains.K_j.array() * e.array().square()).sum();
  const Eigen::VectorXd v = m.qdot / std::max(m.qdot.squaredNorm(), p.pss.eps * p.pss.eps);
  control::ReferenceTorque r;
  r.tau = (p.gains.K_P.array() * e.array() - p.gains.K_D.array() * m.qdot.array()).matrix() +
          v * (m.mass * m.g * m.v_c.z() - a_j);
  r.scale = r.tau.cwiseAbs().maxCoeff() + 1;
  return r;
}

control::LawInfo dampedInfo(control::Supply supply = control::Supply::W_c) {
  control::LawInfo info;
  info.model_free = true;
  info.has_pss = true;
  info.kind = "model-free, regulation (test)";
  info.sigma = "m g zdot_c - a_j";
  info.claim.kind = control::Claim::Kind::passivity;
  info.claim.closure_supply = supply;
  info.claim.literal_supply = supply;
  info.claim.A_j = true;
  info.claim.literal = "dQ <= W_c";
  return info;
}

// Registered once per process (the table keeps its laws for the process's lifetime).
struct Laws {
  LawId right, wrong_claim, no_reference, wrong_reference;
  Laws() {
    right = control::registerLaw("test-damped", dampedInfo(), damped, dampedReference);
    // The same law declaring the relative contact work as its supply: closure cannot hold.
    wrong_claim = control::registerLaw("test-damped-wrong-claim", dampedInfo(control::Supply::W_rel),
                                       damped, dampedReference);
    no_reference = control::registerLaw("test-damped-unreplayed", dampedInfo(), damped);
    // A reference that forgets the PSS term: the replay must catch it.
    wrong_reference = control::registerLaw(
        "test-damped-wrong-reference", dampedInfo(), damped,
        [](const control::LawParams& p, const control::Measurement& m, const control::LawState& s) {
          control::ReferenceTorque r = dampedReference(p, m, s);
          r.tau = (p.gains.K_P.array() * (m.q_des - m.q).array() -
                   p.gains.K_D.array() * m.qdot.array()).matrix();
          return r;
        });
  }
};
const Laws& laws() {
  static const Laws l;
  return l;
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("walker_test_law_table_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

host::HostOptions hostOptions(LawId id, int n) {
  host::HostOptions ho;
  ho.law.id = id;
  ho.law.gains = control::Gains::defaults(n);
  ho.law.gains.K_j.setConstant(0.5);  // a_j large enough to matter
  ho.mode = host::Mode::sampled;
  ho.rate_hz = 2000;
  return ho;
}

/// 0.3 s of the arachnid from a pushed stance under `id` (sampled at 2 kHz), checked.
verify::TrialChecks simulateAndCheck(LawId id) {
  const model::Morphology morph = model::preset("arachnid");
  sim::SimOptions so;
  so.duration = 0.3;
  so.integrator = sim::IntegratorKind::rk_merson;
  so.accuracy = 1e-6;
  sim::Simulation simulation(morph, hostOptions(id, morph.jointCount()), so);
  SimTK::State& s = simulation.initialState();
  for (int k = 0; k < simulation.model().jointCount(); ++k)
    s.updU()[simulation.model().joints()[k].u] = k % 2 ? 0.8 : -0.8;
  s.updU()[simulation.model().baseU() + 3] = 0.1;  // the base moving: W_c and W_rel differ
  std::vector<sim::Sample> samples;
  const sim::RunResult r = simulation.run([&](const sim::Sample& x) { samples.push_back(x); });
  BOOST_TEST_REQUIRE(r.finished, r.stop_reason);
  verify::CheckOptions co;
  co.accuracy = so.accuracy;
  co.law = simulation.host().options().law;
  co.mode = host::Mode::sampled;
  co.robot_energy = simulation.model().gravityPotential(simulation.model().standingState());
  return verify::runChecks(simulation.host().law(), samples, co, false, false);
}

}  // namespace

BOOST_AUTO_TEST_CASE(registration_refuses_what_it_cannot_honour) {
  laws();
  auto refused = [](const std::string& name, const control::LawInfo& info,
                    control::EvaluateFunction f, const std::string& words) {
    try {
      control::registerLaw(name, info, std::move(f));
      BOOST_ERROR("registered " << name);
    } catch (const std::invalid_argument& e) {
      BOOST_TEST(std::string(e.what()).find(words) != std::string::npos, e.what());
    }
  };
  refused("bad name", dampedInfo(), damped, "safe name");
  refused("", dampedInfo(), damped, "safe name");
  refused("eq22", dampedInfo(), damped, "built-in");
  refused("test-damped", dampedInfo(), damped, "already registered");
  refused("test-empty", dampedInfo(), {}, "evaluate function is empty");
  control::LawInfo reads_G = dampedInfo();
  reads_G.inputs.G = true;
  refused("test-reads-G", reads_G, damped, "model_free");
  control::LawInfo cites = dampedInfo();
  cites.claim.paper_equation = 24;
  refused("test-cites", cites, damped, "paper_equation = 24");
  control::LawInfo literal = dampedInfo();
  literal.claim.kind = control::Claim::Kind::lyapunov;
  refused("test-literal", literal, damped, "literal_supply");
  // None of the refused names is known.
  for (const char* n : {"test-empty", "test-reads-G", "test-cites"})
    BOOST_CHECK_THROW(control::parseLawId(n), std::invalid_argument);
}

// A law file's outputs become CSV columns: registerLaw(definition) refuses, naming the
// output, one that would make a bad column, and installs good ones in the row's order.
BOOST_AUTO_TEST_CASE(registration_refuses_a_bad_output_and_keeps_good_ones) {
  const auto value = [](const control::Evaluation& out, const control::LawState&) { return out.a_j; };
  const auto definition = [&](const char* name) {
    control::LawDefinition d;
    d.name = name;
    d.info = dampedInfo();
    d.evaluate = damped;
    d.outputs[0] = {"a_j_out", "W", "the joint dissipation", value};
    d.outputs[1] = {"sigma_req", "W", "the request", value};
    d.output_count = 2;
    return d;
  };
  const auto refused = [](const control::LawDefinition& d, const std::string& words) {
    try {
      control::registerLaw(d);
      BOOST_ERROR("registered " << d.name);
    } catch (const std::invalid_argument& e) {
      BOOST_TEST(std::string(e.what()).find(words) != std::string::npos, e.what());
    }
  };
  control::LawDefinition d = definition("test-out-name");
  d.outputs[1].name = "not safe";
  refused(d, "outputs[1].name 'not safe': expected a safe name");
  d = definition("test-out-twice");
  d.outputs[1].name = "a_j_out";
  refused(d, "outputs[1].name 'a_j_out': another output's name");
  d = definition("test-out-unit");
  d.outputs[0].unit = "";
  refused(d, "outputs[0] 'a_j_out': the unit is empty");
  d = definition("test-out-value");
  d.outputs[1].value = nullptr;
  refused(d, "outputs[1] 'sigma_req': the value function is null");
  d = definition("test-out-count");
  d.output_count = control::kMaxLawOutputs + 1;
  refused(d, "output_count = 9: expected 0..8");
  for (const char* n : {"test-out-name", "test-out-twice", "test-out-unit", "test-out-value", "test-out-count"})
    BOOST_CHECK_THROW(control::parseLawId(n), std::invalid_argument);
  const control::LawEntry& e = control::lawEntry(control::registerLaw(definition("test-out-good")));
  BOOST_TEST_REQUIRE(e.outputs.size() == 2u);
  BOOST_TEST(std::string(e.outputs[0].name) == "a_j_out");
  BOOST_TEST(std::string(e.outputs[1].name) == "sigma_req");
  // The built-in laws: only (36) declares outputs, its kappa, f_v and p_s.
  for (LawId id : control::allLaws()) {
    const std::vector<control::LawOutput>& o = control::lawEntry(id).outputs;
    if (id != LawId::eq36) {
      BOOST_TEST(o.empty(), control::toString(id));
      continue;
    }
    BOOST_TEST_REQUIRE(o.size() == 3u);
    BOOST_TEST(std::string(o[0].name) == control::law36_output::kappa);
    BOOST_TEST(std::string(o[1].name) == control::law36_output::f_v);
    BOOST_TEST(std::string(o[2].name) == control::law36_output::p_s);
    control::Evaluation ev(2);
    ev.f_v = 3, ev.p_s = -1;
    control::LawState st;
    st.kappa = 0.4;
    BOOST_TEST(o[0].value(ev, st) == 0.4);
    BOOST_TEST(o[1].value(ev, st) == 3.0);
    BOOST_TEST(o[2].value(ev, st) == -1.0);
  }
}

BOOST_AUTO_TEST_CASE(a_registered_law_is_named_described_and_evaluated_through_the_table) {
  const LawId id = laws().right;
  BOOST_TEST(!control::isBuiltinLaw(id));
  BOOST_TEST(control::isBuiltinLaw(LawId::eq22));
  BOOST_TEST(std::string(control::toString(id)) == "test-damped");
  BOOST_TEST((control::parseLawId("test-damped") == id));
  const auto names = control::lawNames();
  BOOST_TEST(std::count(names.begin(), names.end(), "test-damped") == 1);
  BOOST_TEST(names.front() == "pd");
  try {
    control::parseLawId("no-such-law");
    BOOST_ERROR("parsed an unknown law");
  } catch (const std::invalid_argument& e) {  // the message lists the registered laws too
    BOOST_TEST(std::string(e.what()).find("test-damped") != std::string::npos, e.what());
  }
  // The table owns the text: the registration's strings may go away.
  {
    std::string text = "a temporary literal";
    control::LawInfo info = dampedInfo();
    info.claim.literal = text.c_str();
    const LawId t = control::registerLaw("test-owned-text", info, damped);
    text.assign(text.size(), 'x');
    BOOST_TEST(std::string(control::lawInfo(t).claim.literal) == "a temporary literal");
    BOOST_TEST((control::lawInfo(t).id == t));
  }
  // control::evaluate dispatches to it; every field the law leaves alone is reset first.
  const int n = 4;
  control::Measurement m(n, 2);
  m.q << 0.1, -0.2, 0.3, 0.0;
  m.q_des.setZero();
  m.qdot << 0.5, -0.1, 0.2, 0.3;
  m.qdot_des.setZero();
  m.mass = 2.0;
  m.v_c = Eigen::Vector3d(0, 0, 0.05);
  control::LawParams p;
  p.id = id;
  p.gains = control::Gains::defaults(n);
  control::validate(p, n);
  control::Evaluation e(n);
  e.a_c = 123;  // stale, from another law
  control::evaluate(p, m, control::LawState{}, e);
  const control::ReferenceTorque ref = dampedReference(p, m, control::LawState{});
  BOOST_TEST((e.tau - ref.tau).cwiseAbs().maxCoeff() < 1e-12);
  BOOST_TEST(e.a_c == 0.0);
  BOOST_TEST(e.spring_energy == 0.5 * (m.q_des - m.q).cwiseAbs2().dot(p.gains.K_P));
  // A law that resizes its Evaluation is stopped, naming it.
  const LawId resizes = control::registerLaw(
      "test-resizes", dampedInfo(), [](const control::LawParams&, const control::Measurement&,
                                       const control::LawState&, control::Evaluation& out) {
        out.tau.resize(1);
      });
  p.id = resizes;
  BOOST_CHECK_THROW(control::evaluate(p, m, control::LawState{}, e), std::logic_error);
  // An id neither built in nor registered is refused by validate.
  p.id = static_cast<LawId>(999999);
  BOOST_CHECK_THROW(control::validate(p, n), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(a_registered_law_runs_in_the_host_and_is_checked_by_its_declared_claim) {
  const verify::TrialChecks c = simulateAndCheck(laws().right);
  BOOST_TEST(c.claim_source == "user");
  for (const verify::CheckInfo& k : verify::kChecks) {
    const verify::CheckResult& r = c.*k.member;
    BOOST_TEST((!r.ran || !r.gating || r.pass), k.name << ": " << r.detail);
  }
  BOOST_TEST(c.closure.ran);
  BOOST_TEST(c.rates.ran);  // A_j declared: a_j recomputed from K_j
  BOOST_TEST(c.pss.ran);
  BOOST_TEST(c.replay.ran);
  BOOST_TEST(c.measurement.ran);
  BOOST_TEST(c.passivity_accounted.ran);
  BOOST_TEST(!c.claims.ran);
  BOOST_TEST(c.claims.detail.find("not applicable: test-damped is not a law of the paper") == 0,
             c.claims.detail);
  BOOST_TEST(c.gatingPassed());
}

BOOST_AUTO_TEST_CASE(a_wrong_declared_closure_fails_closure) {
  const verify::TrialChecks c = simulateAndCheck(laws().wrong_claim);
  BOOST_TEST(c.closure.ran);
  BOOST_TEST(!c.closure.pass);
  BOOST_TEST(c.closure.margin < -10, "margin " << c.closure.margin);
  BOOST_TEST(!c.gatingPassed());
  BOOST_TEST(c.replay.pass);  // the torque is right: only the declaration is wrong
}

BOOST_AUTO_TEST_CASE(the_replay_needs_a_reference_and_catches_a_wrong_one) {
  // Without a reference no output sample is replayed, and that is not reported as a
  // failure to align the samples with the control samples but as a check that cannot run.
  const verify::TrialChecks none = simulateAndCheck(laws().no_reference);
  BOOST_TEST(!none.replay.ran);
  BOOST_TEST(none.replay.detail.find("registered without a reference function") != std::string::npos,
             none.replay.detail);
  BOOST_TEST(none.closure.pass);
  const std::string note = verify::registeredLawNote(laws().no_reference);
  BOOST_TEST(note.find("the replay check does not run") != std::string::npos, note);
  BOOST_TEST(verify::registeredLawNote(LawId::eq22).empty());

  const verify::TrialChecks wrong = simulateAndCheck(laws().wrong_reference);
  BOOST_TEST(wrong.replay.ran);
  BOOST_TEST(!wrong.replay.pass);
  BOOST_TEST(!wrong.gatingPassed());
}

BOOST_AUTO_TEST_CASE(run_verify_runs_a_suite_naming_registered_laws) {
  laws();
  const fs::path dir = scratch("verify");
  fs::create_directories(dir);
  test::writeTinySuite(dir / "suite.json", "law-table", {"test-damped", "test-damped-unreplayed"},
                       0.2);
  verify::VerifyOptions o;
  o.suite = (dir / "suite.json").string();
  o.threads = 2;
  o.progress = false;
  o.out_dir = (dir / "out").string();
  std::ostringstream out;
  BOOST_TEST(verify::runVerify(o, out) == 0, out.str());
  const std::vector<verify::TrialRow> rows = verify::readTrials(dir / "out");
  BOOST_TEST_REQUIRE(rows.size() == 2u);
  for (const verify::TrialRow& r : rows) {
    BOOST_TEST(r.gating_passed, r.law);
    BOOST_TEST(r.findCheck(verify::CheckId::claims) == nullptr);
    BOOST_TEST(r.findCheck(verify::CheckId::closure) != nullptr);
    BOOST_TEST((r.findCheck(verify::CheckId::replay) != nullptr) == (r.law == "test-damped"), r.law);
  }
  std::ifstream f(dir / "out" / "report.md");
  const std::string report((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  BOOST_TEST(report.find("declared by the user, not the paper's") != std::string::npos);
  BOOST_TEST(report.find("Law test-damped-unreplayed is registered by the program") != std::string::npos);
  BOOST_TEST(report.find("the replay check does not run") != std::string::npos);
  // A suite naming a law nobody registered is refused, naming it.
  o.suite = test::writeTinySuite(dir / "bad.json", "law-table", {"never-registered"}, 0.2);
  BOOST_CHECK_THROW(verify::runVerify(o, out), std::invalid_argument);
  fs::remove_all(dir);
}
