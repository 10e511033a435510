// Every check can fail: for each kind of wrong controller a check exists to catch, a
// mutant built here through the runner's test seams (JobRun::host_seam, law_seam; no
// preprocessor switches in production code) makes `verify` exit 1, and the summary's
// gating failures name that check.  The unchanged project passes the same suite.
#include <unistd.h>

#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include <walker/verification/runner/runner.hpp>

#include "support/tiny_suite.hpp"

using namespace walker;
namespace fs = std::filesystem;
using control::Evaluation;
using control::LawParams;
using control::LawState;
using control::Measurement;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("walker_test_mutants_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

/// The ci suite cut to one law, one stance trial of 0.3 s, no convergence study.
std::string suiteFor(control::LawId law) {
  return test::writeTinySuite(scratch(std::string("suite_") + control::toString(law) + ".json"),
                              "mutants", {control::toString(law)}, 0.3);
}

/// The ci suite cut to one of its experiments, for one law and one trial: the controls.
std::string suiteWithExperiment(control::LawId law, const std::string& experiment) {
  nlohmann::json j = nlohmann::json::parse(verify::loadSuiteText("ci"));
  j["name"] = "mutants";
  j["laws"] = {control::toString(law)};
  for (auto& f : j["families"]) f["trials"] = 0;
  j["convergence"]["laws"] = nlohmann::json::array();
  j.erase("maps");
  nlohmann::json kept = nlohmann::json::array();
  for (auto e : j["experiments"])
    if (e["name"] == experiment) {
      e["laws"] = {control::toString(law)};
      e["trials"] = 1;
      kept.push_back(e);
    }
  BOOST_TEST_REQUIRE(kept.size() == 1u, "no experiment " << experiment << " in ci");
  j["experiments"] = kept;
  const fs::path file = scratch("suite_" + experiment + ".json");
  std::ofstream(file) << j.dump(2);
  return file.string();
}

struct Outcome {
  int status = -1;
  std::set<std::string> failed;  ///< the checks named by summary.json's gating failures
};

Outcome verifyWith(control::LawId law, const verify::JobRun& seams, const std::string& name,
                   const std::string& experiment = "") {
  verify::VerifyOptions o;
  o.suite = experiment.empty() ? suiteFor(law) : suiteWithExperiment(law, experiment);
  o.threads = 1;
  o.progress = false;
  o.seams = seams;
  o.out_dir = scratch(name).string();
  std::ostringstream out;
  Outcome r;
  r.status = verify::runVerify(o, out);
  std::ifstream f(fs::path(o.out_dir) / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(f);
  for (const auto& g : s["gating_failures"])
    if (g["check"].is_string()) r.failed.insert(g["check"].get<std::string>());
  return r;
}

std::string names(const std::set<std::string>& s) {
  std::string out;
  for (const auto& n : s) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "(none)" : out;
}

/// A law evaluated by control::evaluate and then changed by `f`.
std::function<void(const LawParams&, const Measurement&, const LawState&, Evaluation&)> variant(
    std::function<void(const LawParams&, const Measurement&, Evaluation&)> f) {
  return [f](const LawParams& p, const Measurement& m, const LawState& s, Evaluation& e) {
    control::evaluate(p, m, s, e);
    f(p, m, e);
  };
}

/// τ_pss = v σ_applied with another v, and τ = τ_rest + τ_pss.
void setPss(const Measurement& m, Evaluation& e, const Eigen::VectorXd& v) {
  e.v = v;
  e.tau_pss = e.sigma_applied * e.v;
  e.tau = e.tau_rest + e.tau_pss;
  e.pss_power = m.qdot.dot(e.tau_pss);
}

void expectCaught(const Outcome& r, const std::string& check) {
  BOOST_TEST(r.status == 1, "exit status " << r.status);
  BOOST_TEST(r.failed.count(check) == 1, "failed: " << names(r.failed) << "; expected " << check);
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_unchanged_project_passes) {
  for (control::LawId law : {control::LawId::eq10, control::LawId::eq22, control::LawId::eq25,
                             control::LawId::eq36}) {
    const Outcome r = verifyWith(law, {}, std::string("clean_") + control::toString(law));
    BOOST_TEST(r.status == 0, control::toString(law) << ": failed " << names(r.failed));
  }
}

BOOST_AUTO_TEST_CASE(a_host_that_never_writes_the_held_torque_fails_replay) {
  verify::JobRun seams;
  seams.host_seam = [](host::HostOptions& ho) {
    ho.hold_override = [](Eigen::VectorXd& tau) { tau.setZero(); };
  };
  expectCaught(verifyWith(control::LawId::eq22, seams, "no_hold"), "replay");
}

BOOST_AUTO_TEST_CASE(a_pss_vector_without_unit_power_fails_pss) {
  // v = q̇/|q̇|: q̇ᵀv = |q̇| ≠ 1.
  verify::JobRun seams;
  seams.host_seam = [](host::HostOptions& ho) {
    ho.evaluate_override = variant([](const LawParams&, const Measurement& m, Evaluation& e) {
      const double n = m.qdot.norm();
      setPss(m, e, n > 0 ? Eigen::VectorXd(m.qdot / n) : Eigen::VectorXd(m.qdot * 0.0));
    });
  };
  const Outcome r = verifyWith(control::LawId::eq22, seams, "bad_v");
  expectCaught(r, "pss");
  BOOST_TEST(r.failed.count("replay") == 1, names(r.failed));
}

BOOST_AUTO_TEST_CASE(a_pss_switched_off_fails_pss) {
  verify::JobRun seams;
  seams.host_seam = [](host::HostOptions& ho) {
    ho.evaluate_override = variant([](const LawParams&, const Measurement& m, Evaluation& e) {
      setPss(m, e, Eigen::VectorXd::Zero(m.jointCount()));
    });
  };
  expectCaught(verifyWith(control::LawId::eq25, seams, "pss_off"), "pss");
}

BOOST_AUTO_TEST_CASE(a_kappa_that_never_falls_fails_law36) {
  // (36) whose κ never moves: the withheld dissipation p_s < 0 is never paid.
  verify::JobRun seams;
  seams.host_seam = [](host::HostOptions& ho) {
    ho.evaluate_override = variant([](const LawParams&, const Measurement&, Evaluation& e) {
      e.kappa_dot = 0;
      e.U_rate = -e.p_s;
    });
  };
  expectCaught(verifyWith(control::LawId::eq36, seams, "kappa", "tight-budget"), "law36");
}

BOOST_AUTO_TEST_CASE(a_kappa_below_its_floor_fails_law36) {
  // (36) scaling K_P by a tenth of its κ state, its own floor lowered to 0.01: the
  // stiffness it uses falls below κ_min = 0.2.
  verify::JobRun seams;
  seams.host_seam = [](host::HostOptions& ho) {
    ho.evaluate_override = [](const LawParams& p, const Measurement& m, const LawState& s,
                              Evaluation& e) {
      LawParams low = p;
      low.law36.kappa_min = 0.01;
      LawState tenth = s;
      tenth.kappa = 0.1 * s.kappa;
      control::evaluate(low, m, tenth, e);
    };
  };
  expectCaught(verifyWith(control::LawId::eq36, seams, "kappa_floor", "tight-budget"), "law36");
}

BOOST_AUTO_TEST_CASE(a_pss_over_its_budget_fails_pss) {
  // (36) with its clamp removed: σ = f_v whatever the budget.
  verify::JobRun seams;
  seams.host_seam = [](host::HostOptions& ho) {
    ho.evaluate_override = [](const LawParams& p, const Measurement& m, const LawState& s,
                              Evaluation& e) {
      LawParams unclamped = p;
      unclamped.pss.budget = 1e9;
      unclamped.law36.torque_limits.resize(0);
      control::evaluate(unclamped, m, s, e);
    };
  };
  expectCaught(verifyWith(control::LawId::eq36, seams, "budget", "tight-budget"), "pss");
}

BOOST_AUTO_TEST_CASE(a_wrong_dissipation_formula_fails_rates) {
  // (10) with a_j doubled, consistently in σ and in what it reports: its own balance still
  // closes, the formula is wrong.
  verify::JobRun seams;
  seams.host_seam = [](host::HostOptions& ho) {
    ho.evaluate_override = variant([](const LawParams&, const Measurement& m, Evaluation& e) {
      const double extra = e.a_j;
      e.a_j += extra;
      e.sigma -= extra;
      e.sigma_applied -= extra;
      setPss(m, e, e.v);
    });
  };
  const Outcome r = verifyWith(control::LawId::eq10, seams, "a_j");
  expectCaught(r, "rates");
  BOOST_TEST(r.failed.count("closure") == 0, names(r.failed));
}

BOOST_AUTO_TEST_CASE(a_wrong_claim_declaration_fails_claims) {
  verify::JobRun seams;
  seams.law_seam = [](control::LawInfo& info) { info.claim.closure_supply = control::Supply::W_c; };
  expectCaught(verifyWith(control::LawId::eq25, seams, "claim"), "claims");
}

BOOST_AUTO_TEST_CASE(a_law_that_misreads_its_contact_terms_fails_replay) {
  // (10) fed half its h_j: the torque differs from the equation on the dense measurement.
  verify::JobRun seams;
  seams.host_seam = [](host::HostOptions& ho) {
    ho.evaluate_override = [](const LawParams& p, const Measurement& m, const LawState& s,
                              Evaluation& e) {
      Measurement wrong = m;
      wrong.h_j *= 0.5;
      control::evaluate(p, wrong, s, e);
    };
  };
  expectCaught(verifyWith(control::LawId::eq10, seams, "h_j"), "replay");
}

// The controls catch wrong laws too: a positive control is where a right law's claim must
// hold, so a law that is not the paper's fails it, naming the expectation.

BOOST_AUTO_TEST_CASE(a_law_without_its_gravity_term_fails_the_fixed_base_control) {
  // (2) without +G_j: on the fixed base its legs fall under gravity and Q rises.
  verify::JobRun seams;
  seams.host_seam = [](host::HostOptions& ho) {
    ho.evaluate_override = variant([](const LawParams&, const Measurement& m, Evaluation& e) {
      e.tau_rest -= m.G_j;
      e.tau -= m.G_j;
    });
  };
  const Outcome clean = verifyWith(control::LawId::eq2, {}, "fb_clean", "fixed-base-passivity");
  BOOST_TEST(clean.status == 0, names(clean.failed));
  expectCaught(verifyWith(control::LawId::eq2, seams, "fb_no_gravity", "fixed-base-passivity"),
               "expectation");
}

BOOST_AUTO_TEST_CASE(a_law_with_its_damping_flipped_fails_the_rigid_feet_control) {
  // (2) with -K_D in its torque (the law's D_j as the paper's: so closure also fails, and
  // the expectation, which is what this test asks about): Q̇ = +q̇ᵀK_D q̇ on the drawn
  // rates, 11 mJ in 0.5 s against the control's 6e-5 J.  ((2) without +G_j is not caught
  // by this control: on pinned feet its deficit stayed 0 (measured); closure and replay
  // catch it.)
  verify::JobRun seams;
  seams.host_seam = [](host::HostOptions& ho) {
    ho.evaluate_override = variant([](const LawParams& p, const Measurement& m, Evaluation& e) {
      const Eigen::VectorXd d = 2 * p.gains.K_D.cwiseProduct(m.qdot);
      e.tau_rest += d;
      e.tau += d;
    });
  };
  const Outcome clean = verifyWith(control::LawId::eq2, {}, "rf_clean", "rigid-feet-passivity");
  BOOST_TEST(clean.status == 0, names(clean.failed));
  expectCaught(verifyWith(control::LawId::eq2, seams, "rf_antidamped", "rigid-feet-passivity"),
               "expectation");
}

BOOST_AUTO_TEST_CASE(a_law_with_its_gravity_term_flipped_fails_the_fixed_base_gas_control) {
  // (10) with -G_j for +G_j, where the suite expects GAS: the legs come to rest where
  // K_P e = 2 G_j, away from the set point.
  verify::JobRun seams;
  seams.host_seam = [](host::HostOptions& ho) {
    ho.evaluate_override = variant([](const LawParams&, const Measurement& m, Evaluation& e) {
      e.tau_rest -= 2 * m.G_j;
      e.tau -= 2 * m.G_j;
    });
  };
  expectCaught(verifyWith(control::LawId::eq10, seams, "fb_gravity_flipped", "fixed-base-gas"),
               "expectation");
}

BOOST_AUTO_TEST_CASE(a_negative_control_fails_when_the_finding_comes_out_held) {
  // The anti-damped control made right again (its variant undone by a seam that restores
  // +K_D): the claim now holds where the suite expects it to fail.
  verify::JobRun seams;
  seams.host_seam = [](host::HostOptions& ho) {
    ho.evaluate_override = [](const LawParams& p, const Measurement& m, const LawState& s,
                              Evaluation& e) { control::evaluate(p, m, s, e); };
  };
  expectCaught(verifyWith(control::LawId::eq2, seams, "neg_undone", "anti-damped-passivity"),
               "expectation");
}


BOOST_AUTO_TEST_CASE(a_robot_driven_past_its_joint_limits_fails_plausible) {
  // A host without its joint stops and a law that pushes a knee past its limit (3 N m
  // added): the run is physically implausible, whatever its energy books say.
  verify::JobRun seams;
  seams.host_seam = [](host::HostOptions& ho) {
    ho.joint_stops = false;
    ho.evaluate_override = variant([](const LawParams&, const Measurement&, Evaluation& e) {
      e.tau[2] += 3.0;
      e.tau_rest[2] += 3.0;
    });
  };
  expectCaught(verifyWith(control::LawId::eq22, seams, "past_limits"), "plausible");
}

BOOST_AUTO_TEST_CASE(a_kappa_that_rises_faster_than_its_surplus_pays_fails_law36) {
  // (36) whose κ rises at its maximum rate whenever p_s > 0 (and κ < 1), whatever the
  // surplus pays: U' = ½κ̇ eᵀK_P,nom e - p_s > 0 where κ could have risen at the paying rate.
  // Only the tight-budget experiment makes the budget bind, so that κ falls and rises.
  verify::JobRun seams;
  seams.host_seam = [](host::HostOptions& ho) {
    ho.evaluate_override = variant([](const LawParams& p, const Measurement& m, Evaluation& e) {
      if (!(e.p_s > 0) || e.kappa >= 1) return;
      const Eigen::VectorXd err = m.q_des - m.q;
      const double E = err.cwiseAbs2().dot(p.gains.K_P);
      e.kappa_dot = p.law36.kappa_rise_max;
      e.U_rate = 0.5 * e.kappa_dot * E - e.p_s;
    });
  };
  const Outcome clean = verifyWith(control::LawId::eq36, {}, "rise_clean", "tight-budget");
  BOOST_TEST(clean.status == 0, names(clean.failed));
  expectCaught(verifyWith(control::LawId::eq36, seams, "rise_fast", "tight-budget"), "law36");
}

// The verifier's own findings, wrong.  GAS judged against bounds 100 times looser than the
// suite's (the bug planted in verification/checks/gas.cpp): the gravity-flipped (10) above, at rest
// on the fixed base an offset K_P e = 2 G_j away from its set point, then comes out as GAS,
// so the case above fails (planted by hand: "failed: closure, lyapunov_accounted, replay;
// expected expectation").  Shown here through the suite's own bounds: 100 times looser, the
// wrong law meets the positive control it fails with the suite's bounds (closure and replay,
// which do not read the bounds, still catch it).
BOOST_AUTO_TEST_CASE(gas_bounds_100_times_looser_pass_the_gravity_flipped_law) {
  verify::JobRun seams;
  seams.host_seam = [](host::HostOptions& ho) {
    ho.evaluate_override = variant([](const LawParams&, const Measurement& m, Evaluation& e) {
      e.tau_rest -= 2 * m.G_j;
      e.tau -= 2 * m.G_j;
    });
  };
  const std::string file = suiteWithExperiment(control::LawId::eq10, "fixed-base-gas");
  nlohmann::json j = nlohmann::json::parse(std::ifstream(file));
  j["gas"]["e_tol"] = 100 * j["gas"]["e_tol"].get<double>();
  j["gas"]["u_tol"] = 100 * j["gas"]["u_tol"].get<double>();
  std::ofstream(file) << j.dump(2);
  verify::VerifyOptions o;
  o.suite = file;
  o.threads = 1;
  o.progress = false;
  o.seams = seams;
  o.out_dir = scratch("gas_bounds_loose").string();
  std::ostringstream out;
  BOOST_TEST(verify::runVerify(o, out) == 1);
  std::ifstream f(fs::path(o.out_dir) / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(f);
  std::set<std::string> failed;
  for (const auto& g : summary["gating_failures"])
    if (g["check"].is_string()) failed.insert(g["check"].get<std::string>());
  BOOST_TEST(failed.count("expectation") == 0, "failed: " << names(failed));
  BOOST_TEST(failed.count("closure") == 1, "failed: " << names(failed));
}
