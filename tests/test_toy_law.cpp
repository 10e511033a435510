// A tenth law through the path the paper's laws take: the toy of tests/laws/toy.cpp is one
// law file (controller/laws/law_file.hpp) and this test.  Installed from its row, it joins
// the table (lawNames, parseLawId, its help and its replay reference), runs through the
// host and the checks in a suite (passing them, its claim judged as declared), fails them
// like any law when its torque is wrong, and, loaded by `walker --plugin`, is listed by
// `walker laws` and verified by `walker verify --laws toy`.
#include <boost/test/unit_test.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include <walker/controller/laws/law_file.hpp>
#include <walker/verification/runner/runner.hpp>
#include <walker/verification/suite/trial_row.hpp>
#include "support/run_walker.hpp"
#include "support/tiny_suite.hpp"

namespace walker::test_laws {
const control::LawDefinition& lawDefinition_toy();  // tests/laws/toy.cpp
}

using namespace walker;
namespace fs = std::filesystem;

namespace {

control::LawId toy() {
  static const control::LawId id = control::registerLaw(test_laws::lawDefinition_toy());
  return id;
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("walker_test_toy_law_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

/// A short ci-like suite of the toy alone: one pushed stance trial of 0.2 s.
fs::path toySuite(const fs::path& dir) {
  const fs::path file = dir / "suite.json";
  test::writeTinySuite(file, "toy-law", {"toy"}, 0.2);
  return file;
}

struct Outcome {
  int status = -1;
  std::set<std::string> failed;  ///< the gating failures' checks
  std::vector<verify::TrialRow> rows;
};

Outcome verifyToy(const std::string& name, const verify::JobRun& seams = {}) {
  const fs::path dir = scratch(name);
  verify::VerifyOptions o;
  o.suite = toySuite(dir).string();
  o.threads = 1;
  o.progress = false;
  o.seams = seams;
  o.out_dir = (dir / "out").string();
  std::ostringstream out;
  Outcome r;
  r.status = verify::runVerify(o, out);
  r.rows = verify::readTrials(dir / "out");
  std::ifstream f(dir / "out" / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(f);
  for (const auto& g : summary["gating_failures"])
    if (g["check"].is_string()) r.failed.insert(g["check"].get<std::string>());
  fs::remove_all(dir);
  return r;
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_toy_joins_the_table_from_its_row) {
  const control::LawId id = toy();
  const control::LawDefinition& d = test_laws::lawDefinition_toy();
  BOOST_TEST(!control::isBuiltinLaw(id));
  BOOST_TEST((control::parseLawId("toy") == id));
  const std::vector<std::string> names = control::lawNames();
  BOOST_TEST((std::find(names.begin(), names.end(), "toy") != names.end()));
  const std::vector<control::LawId> ids = control::lawIds();
  BOOST_TEST((std::find(ids.begin(), ids.end(), id) != ids.end()));
  const control::LawEntry& e = control::lawEntry(id);
  BOOST_TEST(e.name == "toy");
  BOOST_TEST(e.help == d.help);
  BOOST_TEST(static_cast<bool>(e.reference));
  BOOST_TEST((e.info.claim.kind == control::Claim::Kind::passivity));
  BOOST_TEST(e.info.claim.A_j);
  BOOST_TEST(std::string(e.info.sigma) == "m g zdot_c - a_j");
  BOOST_TEST_REQUIRE(e.outputs.size() == 1u);  // its row's output joins its entry
  BOOST_TEST(std::string(e.outputs[0].name) == "toy_a_j");
  // The paper's laws come from the same kind of row: each built-in entry carries its file's
  // help text and its replay reference.
  for (control::LawId b : control::allLaws()) {
    BOOST_TEST(!control::lawEntry(b).help.empty(), control::toString(b));
    BOOST_TEST(static_cast<bool>(control::lawEntry(b).reference), control::toString(b));
  }
}

BOOST_AUTO_TEST_CASE(the_toy_passes_the_host_and_the_checks) {
  toy();
  const Outcome r = verifyToy("clean");
  BOOST_TEST(r.status == 0);
  BOOST_TEST(r.failed.empty());
  BOOST_TEST_REQUIRE(r.rows.size() == 1u);
  const verify::TrialRow& row = r.rows[0];
  BOOST_TEST(row.law == "toy");
  BOOST_TEST(row.gating_passed);
  using verify::CheckId;
  for (CheckId check :
       {CheckId::closure, CheckId::replay, CheckId::measurement, CheckId::pss, CheckId::rates})
    BOOST_TEST(row.findCheck(check) != nullptr, verify::checkInfo(check).name);
  BOOST_TEST(row.findCheck(CheckId::claims) == nullptr);  // not a law of the paper
}

BOOST_AUTO_TEST_CASE(a_wrong_toy_fails_like_any_law) {
  // The toy with 0.5 N m more on its first joint than its equation: the replay (against its
  // own reference) and the closure (against its declared claim) catch it.
  toy();
  verify::JobRun seams;
  seams.host_seam = [](host::HostOptions& ho) {
    ho.evaluate_override = [](const control::LawParams& p, const control::Measurement& m,
                              const control::LawState& s, control::Evaluation& e) {
      control::evaluate(p, m, s, e);
      e.tau[0] += 0.5;
      e.tau_rest[0] += 0.5;
    };
  };
  const Outcome r = verifyToy("wrong", seams);
  BOOST_TEST(r.status == 1);
  BOOST_TEST(r.failed.count("replay") == 1u);
}

BOOST_AUTO_TEST_CASE(the_cli_lists_and_verifies_the_toy) {
  const fs::path dir = scratch("cli");
  const test::Run laws = test::runWalkerIn(dir, {"--plugin", TOY_LAW_PLUGIN, "laws"}, 60);
  BOOST_TEST(laws.status == 0, laws.output);
  BOOST_TEST(laws.output.find("toy") != std::string::npos, laws.output);
  BOOST_TEST(laws.output.find("eq36") != std::string::npos, laws.output);
  BOOST_TEST(laws.output.find("CSV columns: toy_a_j [W]") != std::string::npos, laws.output);
  // Its output is a column of its runs' trajectories, and (36)'s are not.
  const test::Run sim = test::runWalkerIn(
      dir, {"--plugin", TOY_LAW_PLUGIN, "simulate", "--law", "toy", "--duration", "0.02", "--out",
            (dir / "toy.csv").string()},
      120);
  BOOST_TEST_REQUIRE(sim.status == 0, sim.output);
  std::ifstream csv(dir / "toy.csv");
  std::string header;
  std::getline(csv, header);
  const std::string row = "," + header + ",";
  BOOST_TEST(row.find(",toy_a_j,") != std::string::npos, header);
  BOOST_TEST(row.find(",kappa,") == std::string::npos, header);
  const test::Run v = test::runWalkerIn(
      dir, {"--plugin", TOY_LAW_PLUGIN, "verify", "--suite", toySuite(dir).string(), "--laws",
            "toy", "--threads", "1", "--out", (dir / "out").string()},
      300);
  BOOST_TEST(v.status == 0, v.output);
  const std::vector<verify::TrialRow> rows = verify::readTrials(dir / "out");
  BOOST_TEST_REQUIRE(rows.size() == 1u);
  BOOST_TEST(rows[0].law == "toy");
  BOOST_TEST(rows[0].gating_passed);
  fs::remove_all(dir);
}
