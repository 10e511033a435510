// walker falsify on the walker (verification/runner/falsify.hpp): a short search writes a
// reproducible worst row that the replay (walker simulate --initial) reproduces to the
// row's digits; bad options are refused naming the option and its value, and the command
// line exits 2 on them.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include <walker/io/files.hpp>
#include <walker/verification/runner/falsify.hpp>
#include <walker/verification/runner/runner.hpp>
#include <walker/verification/suite/suite.hpp>

#include "support/run_walker.hpp"

using namespace walker;
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

/// A scratch directory with the ci suite cut to 50 ms trials (suite.json).
struct Scratch {
  fs::path dir;
  Scratch() {
    dir = fs::temp_directory_path() / ("walker-test-falsify-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    Json s = Json::parse(verify::loadSuiteText("ci"));
    s["name"] = "tiny";
    s["run"]["duration"] = 0.05;
    std::ofstream(dir / "suite.json") << s.dump(1);
  }
  ~Scratch() { fs::remove_all(dir); }
  std::string suite() const { return (dir / "suite.json").string(); }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

verify::FalsifyOptions tiny(const Scratch& s, const std::string& out) {
  verify::FalsifyOptions o;
  o.suite = s.suite();
  o.law = "eq22";
  o.claim = "literal";
  o.family = "stance";
  o.budget = 3;
  o.threads = 1;
  o.seed = 5;
  o.random = false;
  o.out_dir = (s.dir / out).string();
  return o;
}

bool says(const std::function<void()>& f, const std::string& part) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    BOOST_TEST_MESSAGE(e.what());
    return std::string(e.what()).find(part) != std::string::npos;
  }
  return false;
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_worst_row_replays_to_its_digits) {
  const Scratch s;
  std::ostringstream out;
  const verify::FalsifyOptions o = tiny(s, "out");
  BOOST_TEST(verify::runFalsify(o, out) == 0, out.str());
  const fs::path dir = o.out_dir;
  for (const char* f :
       {"worst.json", "curve.csv", "curve.dat", "curve.gp", "evaluations.jsonl", "summary.json"})
    BOOST_TEST(fs::exists(dir / f), f);
  const Json worst = Json::parse(slurp(dir / "worst.json"));
  BOOST_TEST(worst["state"]["q"].size() == 21u);  // quaternion, position, 14 joints
  BOOST_TEST(worst["state"]["u"].size() == 20u);
  BOOST_TEST(worst["row"]["robustness"]["literal"].is_number());
  BOOST_TEST(worst["row"]["start"] == "equilibrium");
  // The curve: a header and one line per simulation.
  std::istringstream csv(slurp(dir / "curve.csv"));
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  BOOST_TEST(lines == 1 + o.budget);

  const verify::Replay r =
      verify::replayFalsified((dir / "worst.json").string(), (s.dir / "replay.csv").string());
  BOOST_TEST(r.reproduced);
  BOOST_TEST(r.replayed == r.recorded);
  BOOST_TEST(r.recorded == worst["robustness"].get<double>());
  BOOST_TEST(fs::file_size(s.dir / "replay.csv") > 0u);

  // A row whose recorded robustness was changed does not reproduce.
  Json edited = worst;
  edited["row"]["robustness"]["literal"] =
      worst["row"]["robustness"]["literal"].get<double>() + 1e-9;
  std::ofstream(s.dir / "edited.json") << edited.dump(1);
  BOOST_TEST(!verify::replayFalsified((s.dir / "edited.json").string()).reproduced);
  // The command line: replayed, exit 0; the edited row, exit 1.
  const test::Run ok = test::runWalkerIn(s.dir, {"simulate", "--initial", "out/worst.json"}, 120);
  BOOST_TEST(ok.status == 0, ok.output);
  BOOST_TEST(ok.output.find("reproduced to the row's digits") != std::string::npos, ok.output);
  const test::Run bad = test::runWalkerIn(s.dir, {"simulate", "--initial", "edited.json"}, 120);
  BOOST_TEST(bad.status == 1, bad.output);
  BOOST_TEST(bad.output.find("NOT reproduced") != std::string::npos, bad.output);
}

BOOST_AUTO_TEST_CASE(bad_options_are_refused_naming_them) {
  const Scratch s;
  std::ostringstream out;
  auto run = [&](const std::function<void(verify::FalsifyOptions&)>& change) {
    return [&, change] {
      verify::FalsifyOptions o = tiny(s, "bad");
      change(o);
      verify::runFalsify(o, out);
    };
  };
  BOOST_TEST(says(run([](auto& o) { o.law = "eq99"; }), "eq99"));
  BOOST_TEST(says(run([](auto& o) { o.budget = 0; }), "--budget 0"));
  BOOST_TEST(says(run([](auto& o) { o.law = "eq27"; }), "--family stance: it runs"));
  BOOST_TEST(says(run([](auto& o) { o.family = "nowhere"; }), "--family 'nowhere'"));
  BOOST_TEST(says(run([](auto& o) { o.claim = "gas"; }), "--claim gas: law eq22"));
  BOOST_TEST(says(run([](auto& o) { o.claim = "maybe"; }), "--claim 'maybe'"));
  BOOST_TEST(says(run([](auto& o) { o.law = "pd"; }), "--law pd"));
  BOOST_TEST(says(run([](auto& o) { o.experiment = "nothing"; }), "--experiment 'nothing'"));
  BOOST_TEST(says(run([](auto& o) { o.threads = 0; }), "--threads 0"));
  BOOST_TEST(!fs::exists(s.dir / "bad" / "worst.json"));
  // A file that is not a row file of walker falsify.
  std::ofstream(s.dir / "not-a-row.json") << "{\"row\": {}}";
  BOOST_TEST(says([&] { verify::replayFalsified((s.dir / "not-a-row.json").string()); },
                  "missing key \"falsify\""));

  for (const auto& [args, part] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"falsify", "--law", "eq99", "--family", "stance"}, "eq99"},
           {{"falsify", "--law", "eq22", "--family", "stance", "--budget", "0"}, "--budget 0"},
           {{"falsify", "--law", "eq27", "--family", "stance"}, "--family stance"}}) {
    const test::Run r = test::runWalkerIn(s.dir, args, 60);
    BOOST_TEST(r.status == 2, r.output);
    BOOST_TEST(r.output.find(part) != std::string::npos, r.output);
  }
}

// A suite's "falsify" section (suite.hpp FalsifySearch): a job of study "falsify" whose row
// is the search's worst trial with both methods' outcome, read back, reported under "Worst
// cases found" and resumed like any job; and the section's bad values refused by path.
BOOST_AUTO_TEST_CASE(a_suite_runs_its_falsify_section_as_a_job) {
  const Scratch s;
  Json suite = Json::parse(verify::loadSuiteText("ci"));
  suite["name"] = "falsify-only";
  suite["laws"] = {"eq22"};
  suite["run"]["duration"] = 0.05;
  for (Json& f : suite["families"]) f["trials"] = 0;
  suite["convergence"]["laws"] = Json::array();
  suite.erase("experiments");
  suite.erase("maps");
  suite["falsify"] = {{{"law", "eq22"}, {"claim", "literal"}, {"family", "stance"}, {"budget", 2}}};
  std::ofstream(s.dir / "f.json") << suite.dump(1);
  verify::VerifyOptions o;
  o.suite = (s.dir / "f.json").string();
  o.out_dir = (s.dir / "run").string();
  o.threads = 1;
  o.progress = false;
  std::ostringstream out;
  BOOST_TEST(verify::runVerify(o, out) == 0, out.str());
  const auto rows = verify::readTrials(s.dir / "run");
  BOOST_REQUIRE(rows.size() == 1u);
  const verify::TrialRow& r = rows.front();
  BOOST_TEST((r.study == verify::Study::falsify));
  BOOST_TEST(r.finding == "literal");
  BOOST_TEST(r.falsify.ran);
  BOOST_TEST(r.falsify.budget == 2);
  BOOST_TEST(r.falsify.q.size() == 21u);
  BOOST_TEST(r.falsify.search_worst == r.robustness.literal);
  BOOST_TEST(!std::isnan(r.falsify.random_worst));
  const std::string md = slurp(s.dir / "run" / "report.md");
  BOOST_TEST(md.find("## Worst cases found") != std::string::npos, md);
  BOOST_TEST(md.find("| eq22 | literal | stance | the suite's | 2 |") != std::string::npos, md);
  // Resumed with every job done: nothing runs, nothing changes.
  const std::string before = slurp(s.dir / "run" / "trials.jsonl");
  o.resume = true;
  BOOST_TEST(verify::runVerify(o, out) == 0);
  BOOST_TEST(slurp(s.dir / "run" / "trials.jsonl") == before);

  auto refused = [&](const std::function<void(Json&)>& change, const std::string& part) {
    Json bad = suite;
    change(bad["falsify"][0]);
    try {
      verify::parseSuite(bad.dump(), "bad");
    } catch (const std::invalid_argument& e) {
      BOOST_TEST_MESSAGE(e.what());
      return std::string(e.what()).find(part) != std::string::npos;
    }
    return false;
  };
  BOOST_TEST(refused([](Json& f) { f["budget"] = 0; }, "/falsify/0/budget"));
  BOOST_TEST(refused([](Json& f) { f["family"] = "nowhere"; }, "/falsify/0/family"));
  BOOST_TEST(refused([](Json& f) { f["law"] = "eq99"; }, "/falsify/0/law"));
  BOOST_TEST(refused([](Json& f) { f["claim"] = "maybe"; }, "/falsify/0/claim"));
  BOOST_TEST(refused([](Json& f) { f["extra"] = 1; }, "/falsify/0/extra"));
}
