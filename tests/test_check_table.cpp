// Tests of the check table (verification/checks/checks.hpp): a check is one function and one row.
// A check added here through the same path as the built-in ones (registerCheck: a function
// and its row) runs in a suite's trials and reaches the trial row, summary.json, the JUnit
// file and the terminal table; made to fail, it fails the run naming itself.  The table's
// rows are consistent with the ids and the rows' policies.
#include <unistd.h>

#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include <walker/core/demand.hpp>
#include <walker/io/files.hpp>
#include <walker/verification/checks/checks.hpp>
#include <walker/verification/runner/runner.hpp>
#include <walker/verification/suite/suite.hpp>
#include <walker/verification/suite/trial_row.hpp>

#include "support/tiny_suite.hpp"

using namespace walker;
namespace fs = std::filesystem;

namespace {

/// The toy check's bound on the base's height [m]: every sample's base at least this high.
double g_lowest_base = -1e9;

/// The toy check: one function.  The base's origin above g_lowest_base at every sample,
/// against a 1 mm tolerance.
verify::CheckResult baseAboveBound(const verify::CheckContext& x, const verify::TrialChecks&) {
  verify::CheckResult r;
  for (const sim::Sample& s : x.samples) r.add(g_lowest_base - s.trunk_pos[2], 1e-3, s.t);
  if (!r.pass) r.detail = "the base went below the toy bound";
  return r;
}

/// ... and one row.
verify::CheckId toyCheck() {
  static const verify::CheckId id = verify::registerCheck(
      {"toy_base_height", nullptr, "a base lower than the toy bound (a check added by a test)",
       verify::CheckGating{}, verify::ToleranceRule::criterion, {"toy", 5}, baseAboveBound});
  return id;
}

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("walker_test_check_table_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

/// One law, one short trial: the ci suite cut down.
std::string tinySuite() {
  return test::writeTinySuite(scratch("suite.json"), "tiny", {"eq22"}, 0.05);
}

struct Run {
  int status = -1;
  std::string terminal, junit, row;
  nlohmann::json summary;
};

Run runTiny(const std::string& name) {
  verify::VerifyOptions o;
  o.suite = tinySuite();
  o.convergence = false;
  o.progress = false;
  o.threads = 1;
  const fs::path dir = scratch(name);
  o.out_dir = dir.string();
  o.junit = (dir.string() + ".junit.xml");
  std::ostringstream out;
  Run r;
  r.status = verify::runVerify(o, out);
  r.terminal = out.str();
  r.summary = nlohmann::json::parse(io::readRegularFile((dir / "summary.json").string(), 1 << 26));
  r.junit = io::readRegularFile(o.junit, 1 << 26);
  r.row = io::readRegularFile((dir / "trials.jsonl").string(), 1 << 26);
  return r;
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_table_is_in_id_order_and_consistent) {
  BOOST_TEST(verify::kChecks.size() == verify::kBuiltinCheckCount);
  BOOST_TEST(verify::checkInfo(verify::CheckId::physics).name == "physics");
  BOOST_TEST(verify::checkInfo(verify::CheckId::gas).name == "gas");
  BOOST_TEST(verify::checkInfo(verify::CheckId::expectation).name == "expectation");
  for (std::size_t i = 0; i < verify::kChecks.size(); ++i) {
    const verify::CheckInfo& k = verify::kChecks[i];
    BOOST_TEST_INFO(k.name);
    BOOST_TEST(static_cast<bool>(k.run));
    BOOST_TEST(k.member != nullptr);
    BOOST_TEST((verify::findCheckId(k.name) == static_cast<verify::CheckId>(i)));
    // Only an energy balance's tolerance is an estimate that ungates it.
    if (k.gating.estimate_ungates) BOOST_TEST((k.tolerance == verify::ToleranceRule::integration));
  }
  BOOST_CHECK_THROW(verify::registerCheck({"closure", nullptr, "", {}, {}, {}, baseAboveBound}),
                    std::invalid_argument);
  BOOST_CHECK_THROW(verify::registerCheck({"no_function", nullptr, "", {}, {}, {}, nullptr}),
                    std::invalid_argument);
  // An id beyond the table is a bug, not a result: it stops loudly (WALKER_DEMAND).
  verify::RowChecks checks;
  BOOST_CHECK_THROW(checks[static_cast<verify::CheckId>(verify::checkTable().size() + 5)],
                    InvariantError);
}

BOOST_AUTO_TEST_CASE(an_added_check_reaches_the_row_the_summary_and_junit) {
  const verify::CheckId id = toyCheck();
  BOOST_TEST(verify::checkInfo(id).name == "toy_base_height");

  g_lowest_base = -1e9;  // holds
  const Run pass = runTiny("pass");
  BOOST_TEST(pass.status == 0, pass.terminal);
  BOOST_TEST(pass.row.find("\"toy_base_height\":{\"pass\":true") != std::string::npos, pass.row);
  BOOST_TEST(pass.summary["groups"][0]["checks"]["toy_base_height"]["run"].get<int>() == 1);
  BOOST_TEST(pass.summary["groups"][0]["checks"]["toy_base_height"]["passed"].get<int>() == 1);
  BOOST_TEST(pass.junit.find("toy_base_height\">") != std::string::npos, pass.junit);
  BOOST_TEST(pass.terminal.find("  toy") != std::string::npos, pass.terminal);
  BOOST_TEST(pass.terminal.find("  1/1") != std::string::npos, pass.terminal);

  g_lowest_base = 1e9;  // fails: the run fails, naming the check
  const Run fail = runTiny("fail");
  BOOST_TEST(fail.status != 0);
  BOOST_TEST(fail.row.find("\"toy_base_height\":{\"pass\":false") != std::string::npos, fail.row);
  bool named = false;
  for (const auto& g : fail.summary["gating_failures"])
    named = named || g.value("check", nlohmann::json()).dump() == "\"toy_base_height\"";
  BOOST_TEST(named, fail.summary["gating_failures"].dump(1));
  BOOST_TEST(fail.junit.find("toy_base_height\"><failure message=") != std::string::npos,
             fail.junit);

  // The rows read back (merge, report) keep it by id.
  std::string line = fail.row.substr(0, fail.row.find('\n'));
  const verify::TrialRow row = verify::parseRow(line, "trials.jsonl:1");
  BOOST_TEST_REQUIRE(row.findCheck(id) != nullptr);
  BOOST_TEST(!row.findCheck(id)->pass);
  BOOST_TEST(row.findCheck(id)->detail == "the base went below the toy bound");
}
