// Tests of verification/runner/runner.cpp and suite.cpp: seeding, determinism across thread
// counts and shards, suite-file errors, and the ci suite's gating checks on a few trials.
#include <unistd.h>

#include <boost/test/unit_test.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include <walker/io/files.hpp>
#include <sstream>

#include <walker/verification/report/report.hpp>
#include <walker/verification/runner/runner.hpp>

using namespace walker;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() /
                     ("walker_test_runner_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

// A small suite: two laws, short trials, a tiny convergence study.
std::string smallSuite() {
  nlohmann::json j = nlohmann::json::parse(verify::loadSuiteText("ci"));
  j["name"] = "small";
  j["laws"] = {"eq22", "eq36"};
  j["run"]["duration"] = 0.2;
  // The ci suite's stance and drop families, for every law, at the run's duration.
  nlohmann::json stance = j["families"][0], drop = j["families"][3];
  stance.erase("laws");
  stance["trials"] = 2;
  drop["trials"] = 1;
  j["families"] = {stance, drop};
  j["convergence"]["laws"] = {"eq22"};
  j["convergence"]["trials"] = 1;
  j["convergence"]["duration"] = 0.2;
  j["convergence"]["eps"] = {0.1, 0.01};
  j["convergence"]["rates"] = {1000, 4000};
  j.erase("experiments");
  j.erase("maps");
  const fs::path file = scratch("suite.json");
  std::ofstream(file) << j.dump(2);
  return file.string();
}

// trials.jsonl rows without their timing fields.
std::vector<nlohmann::json> rowsWithoutTiming(const fs::path& dir) {
  std::vector<nlohmann::json> rows;
  std::ifstream f(dir / "trials.jsonl");
  for (std::string line; std::getline(f, line);) {
    if (line.empty()) continue;
    nlohmann::json r = nlohmann::json::parse(line);
    r.erase("wall_seconds");
    rows.push_back(r);
  }
  return rows;
}

int runInto(verify::VerifyOptions o, const fs::path& dir) {
  o.out_dir = dir.string();
  std::ostringstream out;
  return verify::runVerify(o, out);
}

}  // namespace

BOOST_AUTO_TEST_CASE(trial_seeds_are_splitmix64_outputs) {
  // SplitMix64 seeded with 1: its first outputs, from the reference algorithm.
  verify::SplitMix64 g(1);
  const std::uint64_t first = g.next(), second = g.next();
  BOOST_TEST(first == 0x910a2dec89025cc1ull);
  BOOST_TEST(second == 0xbeeb8da1658eec67ull);
  BOOST_TEST(verify::trialSeed(1, 0) == first);
  BOOST_TEST(verify::trialSeed(1, 1) == second);
  double lo = 1, hi = 0;
  for (int i = 0; i < 10000; ++i) {
    const double u = g.uniform(-2, 3);
    lo = std::min(lo, u), hi = std::max(hi, u);
  }
  BOOST_TEST(lo >= -2);
  BOOST_TEST(hi < 3);
  BOOST_TEST(lo < -1.99);
  BOOST_TEST(hi > 2.99);
}

BOOST_AUTO_TEST_CASE(initial_states_follow_the_family) {
  const verify::Suite s = verify::loadSuite("ci");
  const model::Morphology m = model::preset("arachnid");
  for (const verify::Family& f : s.families) {
    for (int k = 0; k < 50; ++k) {
      verify::SplitMix64 rng(verify::trialSeed(7, k));
      const verify::InitialState x = verify::drawInitialState(f, m, rng);
      const auto joints = m.joints();
      for (size_t j = 0; j < joints.size(); ++j) {
        BOOST_TEST(std::abs(x.q[j] - m.posture[j]) <= f.joint_range + 1e-15);
        BOOST_TEST(x.q[j] >= joints[j]->lower);
        BOOST_TEST(x.q[j] <= joints[j]->upper);
        BOOST_TEST(std::abs(x.qdot[j]) <= f.joint_rate);
      }
      BOOST_TEST(std::abs(x.rpy[0]) <= f.tilt_deg * M_PI / 180);
      BOOST_TEST(std::abs(x.rpy[1]) <= f.tilt_deg * M_PI / 180);
      for (int a = 0; a < 3; ++a) {
        BOOST_TEST(std::abs(x.v[a]) <= f.base_speed);
        BOOST_TEST(std::abs(x.w[a]) <= f.base_rate);
      }
      BOOST_TEST(x.lift >= f.lift_min);
      BOOST_TEST(x.lift <= f.lift_max);
    }
  }
}

BOOST_AUTO_TEST_CASE(results_do_not_depend_on_threads_or_shards) {
  verify::VerifyOptions o;
  o.suite = smallSuite();
  o.threads = 1;
  const fs::path one = scratch("one"), two = scratch("two"), s0 = scratch("s0"),
                 s1 = scratch("s1"), merged = scratch("merged");
  runInto(o, one);
  o.threads = 2;
  runInto(o, two);
  o.shards = 2;
  o.shard = 0;
  runInto(o, s0);
  o.shard = 1;
  runInto(o, s1);
  report::mergeShards({s0, s1}, merged);
  const auto a = rowsWithoutTiming(one), b = rowsWithoutTiming(two), c = rowsWithoutTiming(merged);
  BOOST_TEST_REQUIRE(a.size() == 10u);  // 2 laws x 3 trials + eq22 x (2 eps + 2 rates)
  BOOST_TEST_REQUIRE(b.size() == a.size());
  BOOST_TEST_REQUIRE(c.size() == a.size());
  for (size_t i = 0; i < a.size(); ++i) {
    BOOST_TEST_INFO("job " << i);
    BOOST_TEST(a[i] == b[i]);
    BOOST_TEST(a[i] == c[i]);
  }
  // A shard alone is not the whole suite: merging it alone is refused (a gap).
  BOOST_CHECK_THROW(report::mergeShards({s0}, scratch("gap")), report::ReportError);
}

std::string readText(const fs::path& file) {
  std::ifstream f(file, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::vector<std::string> lines(const fs::path& file) {
  std::vector<std::string> out;
  std::ifstream f(file);
  for (std::string l; std::getline(f, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

BOOST_AUTO_TEST_CASE(an_interrupted_run_resumed_equals_an_uninterrupted_one) {
  verify::VerifyOptions o;
  o.suite = smallSuite();
  o.threads = 2;
  o.progress = false;
  const fs::path full = scratch("full"), part = scratch("part");
  BOOST_TEST_REQUIRE(runInto(o, full) == 0);
  const std::vector<std::string> rows = lines(full / "trials.jsonl");
  BOOST_TEST_REQUIRE(rows.size() == 10u);

  // SIGINT while the suite runs: the rows done are kept, the run says it was interrupted.
  std::atomic<int> status{-1};
  std::thread run([&] { status = runInto(o, part); });
  while (lines(part / "trials.partial.jsonl").empty())
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::raise(SIGINT);
  run.join();
  BOOST_TEST(status == 130);
  const std::size_t kept = lines(part / "trials.partial.jsonl").size();
  BOOST_TEST(kept >= 1u);
  BOOST_TEST(kept < rows.size());
  BOOST_TEST(!fs::exists(part / "trials.jsonl"));
  BOOST_TEST(readText(part / "report.md").find("INTERRUPTED") != std::string::npos);
  const nlohmann::json partial_summary = nlohmann::json::parse(readText(part / "summary.json"));
  BOOST_TEST(!partial_summary["complete"].get<bool>());

  // --resume runs the rest: the rows are those of the uninterrupted run, byte for byte.
  o.resume = true;
  BOOST_TEST(runInto(o, part) == 0);
  BOOST_TEST(readText(part / "trials.jsonl") == readText(full / "trials.jsonl"));
  BOOST_TEST(readText(part / "summary.json") == readText(full / "summary.json"));
  BOOST_TEST(!fs::exists(part / "trials.partial.jsonl"));

  // A partial file cut short in its last line: that line is dropped and its job rerun.
  const fs::path cut = scratch("cut");
  fs::create_directories(cut);
  fs::copy_file(full / "plan.json", cut / "plan.json");
  {
    std::ofstream f(cut / "trials.partial.jsonl");
    f << rows[0] << "\n" << rows[1] << "\n" << rows[2].substr(0, rows[2].size() / 2);
  }
  BOOST_TEST(runInto(o, cut) == 0);
  BOOST_TEST(readText(cut / "trials.jsonl") == readText(full / "trials.jsonl"));
  BOOST_TEST(readText(cut / "report.md").find("cut short") != std::string::npos);

  // Rows of another run are refused, naming the file and line.
  const fs::path foreign = scratch("foreign");
  fs::create_directories(foreign);
  fs::copy_file(full / "plan.json", foreign / "plan.json");
  {
    verify::VerifyOptions other = o;
    other.resume = false;
    other.seed = 99;
    const fs::path other_dir = scratch("other");
    BOOST_TEST(runInto(other, other_dir) == 0);
    std::ofstream f(foreign / "trials.partial.jsonl");
    f << lines(other_dir / "trials.jsonl").at(0) << "\n";
  }
  try {
    runInto(o, foreign);
    BOOST_FAIL("resumed from another run's rows");
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    BOOST_TEST(msg.find("trials.partial.jsonl:1: master seed 99, but the plan's is ") !=
                   std::string::npos,
               msg);
  }
}

BOOST_AUTO_TEST_CASE(a_new_run_leaves_nothing_stale_and_refuses_an_unwritable_directory) {
  verify::VerifyOptions o;
  o.suite = smallSuite();
  o.progress = false;
  o.trials = 0;
  o.convergence = false;
  const fs::path dir = scratch("stale");
  fs::create_directories(dir);
  for (const char* f : {"summary.json", "report.md", "trials.jsonl", "timing.jsonl"})
    std::ofstream(dir / f) << "old\n";
  runInto(o, dir);  // no jobs: nothing verified
  BOOST_TEST(readText(dir / "summary.json") != "old\n");
  BOOST_TEST(readText(dir / "trials.jsonl").empty());
  // A directory that cannot be created fails before any trial runs, naming it.
  try {
    runInto(o, fs::path("/proc/walker-no-such-dir"));
    BOOST_FAIL("ran into an unwritable directory");
  } catch (const std::runtime_error& e) {
    BOOST_TEST(std::string(e.what()).find("/proc/walker-no-such-dir") != std::string::npos,
               e.what());
  }
}

// Links planted where the old writer put its temporaries, or at the outputs themselves, are
// never followed; a second run on a directory in use is refused at once, naming the first.
BOOST_AUTO_TEST_CASE(planted_links_and_a_second_run_change_nothing_outside) {
  verify::VerifyOptions o;
  o.suite = smallSuite();
  o.progress = false;
  o.trials = 0;
  o.convergence = false;
  const fs::path dir = scratch("planted");
  fs::create_directories(dir);
  const fs::path victim = scratch("victim.txt");
  std::ofstream(victim) << "precious";
  for (const char* f : {"trials.jsonl.tmp", "summary.json.tmp", "report.md.tmp",
                        "trials.partial.jsonl.tmp", "trials.jsonl", "report.md"})
    fs::create_symlink(victim, dir / f);
  o.junit = (dir / "jx.xml").string();
  fs::create_symlink(victim, dir / "jx.xml.tmp");
  runInto(o, dir);
  BOOST_TEST(readText(victim) == "precious");
  BOOST_TEST(!fs::is_symlink(dir / "trials.jsonl"));
  BOOST_TEST(readText(dir / "jx.xml").find("<testsuites") != std::string::npos);
  {
    const io::DirectoryLock held(dir, "walker verify --suite other");
    BOOST_CHECK_EXCEPTION(runInto(o, dir), io::WriteError, [&](const io::WriteError& e) {
      return std::string(e.what()).rfind(dir.string() + " is in use: walker verify --suite other", 0) == 0;
    });
  }
  runInto(o, dir);  // the lock went with its holder
  fs::remove_all(dir);
  fs::remove(victim);
}

BOOST_AUTO_TEST_CASE(realistic_suite_sweeps_rate_gaf_and_torque_limit) {
  const verify::Suite s = verify::loadSuite("realistic");
  BOOST_TEST(std::string(toString(s.run.spec.tier)) == "realistic");
  BOOST_TEST(s.sweep.size() == 6u);
  const auto jobs = verify::planJobs(s);
  std::set<std::string> configs;
  for (const auto& j : jobs)
    configs.insert(std::to_string(j.config.spec.rate_hz) + control::toString(j.config.spec.gaf) +
                   std::to_string(j.config.spec.torque_scale));
  BOOST_TEST(configs.size() == 7u);  // the base configuration and six changes of it
  nlohmann::json j = nlohmann::json::parse(verify::loadSuiteText("realistic"));
  j["sweep"][1]["rate"] = 10;  // a typo of rate_hz
  j["sweep"][2]["gaf"] = "sonar";
  try {
    verify::parseSuite(j.dump(), "sweep.json");
    BOOST_FAIL("accepted a bad sweep");
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    BOOST_TEST(msg.find("/sweep/1/rate") != std::string::npos, msg);
    BOOST_TEST(msg.find("/sweep/2/gaf: found \"sonar\"") != std::string::npos, msg);
  }
}

BOOST_AUTO_TEST_CASE(suite_file_errors_name_the_field) {
  nlohmann::json j = nlohmann::json::parse(verify::loadSuiteText("ci"));
  j["run"]["accuracy"] = -1;
  j["laws"][0] = "eq99";
  j["families"][0]["trails"] = 3;
  try {
    verify::parseSuite(j.dump(), "bad.json");
    BOOST_FAIL("accepted a bad suite");
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    BOOST_TEST(msg.find("/run/accuracy: found -1") != std::string::npos, msg);
    BOOST_TEST(msg.find("/laws/0: found \"eq99\"") != std::string::npos, msg);
    BOOST_TEST(msg.find("/families/0/trails") != std::string::npos, msg);
  }
  verify::VerifyOptions o;
  o.shards = 2;
  o.shard = 2;
  std::ostringstream out;
  BOOST_CHECK_THROW(verify::runVerify(o, out), std::invalid_argument);
}

// The ci suite, one trial per family and experiment, no convergence study: every gating
// check passes for all nine laws, and every control meets its expectation.
BOOST_AUTO_TEST_CASE(ci_suite_gating_checks_pass_on_a_few_trials) {
  verify::VerifyOptions o;
  o.suite = "ci";
  o.trials = 1;
  o.convergence = false;
  o.threads = 2;
  const fs::path dir = scratch("ci");
  const int status = runInto(o, dir);
  std::ifstream f(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(f);
  BOOST_TEST(summary["rows"].get<double>() == verify::plannedJobCount(verify::effectiveSuite(o)));
  BOOST_TEST(summary["complete"].get<bool>());
  BOOST_TEST(status == 0, "gating failures: " << summary["gating_failures"].dump(1));
}
