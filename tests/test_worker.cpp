// Tests of the runner's worker processes (verify::VerifyOptions::worker): each job of a
// suite runs in a process of its own, which is killed at the job's wall budget and on
// interrupt, so that a job that never returns (here a registered law whose evaluation
// never does) neither hangs the suite nor survives an interrupt.
//
// This program is its own worker: run as `test_worker verify-worker ARGS` it registers
// the same laws and runs one job (verify::runWorker), as a program of your own with
// registered laws would.
#include <sys/wait.h>
#include <unistd.h>

#include <boost/test/unit_test.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <thread>

#include <walker/controller/law_table.hpp>
#include <walker/verification/runner/runner.hpp>

using namespace walker;
namespace fs = std::filesystem;

namespace {

// A law whose evaluation never returns: the trial's own wall budget (checked between
// steps) cannot stop it.
void hang(const control::LawParams&, const control::Measurement&, const control::LawState&,
          control::Evaluation&) {
  for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
}

void registerTestLaws() {
  control::LawInfo info;
  info.model_free = true;
  info.kind = "model-free, never returns (test)";
  info.sigma = "0";
  info.claim.kind = control::Claim::Kind::passivity;
  info.claim.closure_supply = control::Supply::W_c;
  info.claim.literal_supply = control::Supply::W_c;
  info.claim.literal = "dQ <= W_c";
  control::registerLaw("test-hang", info, hang);
}

// Two laws, one trial each: job 0 is eq22, job 1 the law that never returns.  The
// simulation's budget is 2 s (the eq22 job needs more than 0.25 s under the sanitizers), so
// a worker is killed at 2 x 2 + 2 = 6 s.
const char* kSuite = R"({
  "name": "worker-tiny", "master_seed": 3, "morphology": "arachnid",
  "laws": ["eq22", "test-hang"],
  "run": {"duration": 0.03, "output_interval": 0.01, "integrator": "rk-merson",
          "accuracy": 1e-06, "mode": "sampled", "rate_hz": 4000, "pss": "regularized",
          "eps": 0.01, "pss_budget": 0, "law36_budget": 1.5, "max_steps": 2000000,
          "max_wall_seconds": 2},
  "families": [{"name": "stance", "trials": 1, "joint_range": 0.05, "tilt_deg": 3,
                "base_speed": 0.1, "base_rate": 0.3, "joint_rate": 1.0, "lift": [0, 0]}],
  "tracking": {"amplitude": 0.05, "frequency": [0.5, 1.5]},
  "gas": {"e_tol": 0.02, "u_tol": 0.05},
  "expect": {"literal": [], "gas": []},
  "convergence": {"laws": [], "trials": 1, "duration": 0.03, "eps": [0.01],
                  "eps_integrator": "cpodes", "eps_accuracy": 1e-08, "rates": [4000],
                  "rate_pss": "paper", "rate_integrator": "rk-merson", "rate_accuracy": 1e-06}
})";

struct Dir {
  fs::path path = fs::temp_directory_path() / ("walker_test_worker_" + std::to_string(::getpid()));
  Dir() {
    fs::remove_all(path);
    fs::create_directories(path);
    std::ofstream(path / "suite.json") << kSuite;
  }
  ~Dir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

verify::VerifyOptions options(const Dir& d, const std::string& out) {
  verify::VerifyOptions o;
  o.suite = (d.path / "suite.json").string();
  o.threads = 2;
  o.progress = false;
  o.out_dir = (d.path / out).string();
  o.worker = {fs::read_symlink("/proc/self/exe").string(), "verify-worker"};
  return o;
}

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_job_that_never_returns_is_killed_at_its_wall_budget) {
  Dir d;
  std::ostringstream out;
  const auto t0 = std::chrono::steady_clock::now();
  const int status = verify::runVerify(options(d, "out"), out);
  const double wall = since(t0);
  BOOST_TEST(status == 1, out.str());  // the killed job is an error row: gating fails
  BOOST_TEST(wall >= 6.0);
  BOOST_TEST(wall < 30.0);
  const std::vector<verify::TrialRow> rows = verify::readTrials(d.path / "out");
  BOOST_TEST_REQUIRE(rows.size() == 2u);
  BOOST_TEST(rows[0].law == "eq22");
  BOOST_TEST(rows[0].ok, rows[0].error);
  BOOST_TEST(rows[0].gating_passed);
  BOOST_TEST(rows[1].law == "test-hang");
  BOOST_TEST(!rows[1].ok);
  BOOST_TEST(rows[1].error.find("killed at its wall budget (6.0 s") != std::string::npos,
             rows[1].error);
  BOOST_TEST(rows[1].wall_seconds >= 6.0);
  // No worker's row file is left behind.
  for (const auto& e : fs::directory_iterator(d.path / "out"))
    BOOST_TEST(e.path().filename().string().rfind(".worker-", 0) != 0, e.path());
}

BOOST_AUTO_TEST_CASE(an_interrupt_kills_the_workers) {
  Dir d;
  std::ostringstream out;
  std::atomic<int> status{-1};
  const auto t0 = std::chrono::steady_clock::now();
  std::thread run([&] { status = verify::runVerify(options(d, "int"), out); });
  // Interrupt once job 0's row is written (the signal handlers are in place by then) and
  // the job that never returns is running.
  const fs::path partial = d.path / "int" / "trials.partial.jsonl";
  std::error_code ec;
  while (!(fs::exists(partial) && fs::file_size(partial, ec) > 0) && since(t0) < 10)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::raise(SIGINT);
  run.join();
  BOOST_TEST(status == 130, out.str());
  BOOST_TEST(since(t0) < 6.0);  // before the budget would have killed it
  BOOST_TEST(!fs::exists(d.path / "int" / "trials.jsonl"));
}

/// The processes whose command line holds `word` and `also`.
std::vector<pid_t> processesWith(const std::string& word, const std::string& also) {
  std::vector<pid_t> found;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream f(e.path() / "cmdline", std::ios::binary);
    const std::string cmd((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (cmd.find(word) != std::string::npos && cmd.find(also) != std::string::npos)
      found.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return found;
}

// A runner killed outright (SIGKILL: no handler runs) takes its workers with it, even the
// one whose job never returns.
BOOST_AUTO_TEST_CASE(workers_die_with_their_runner) {
  Dir d;
  const fs::path out = d.path / "orphan";
  const pid_t runner = ::fork();
  BOOST_TEST_REQUIRE(runner >= 0);
  if (runner == 0) {
    std::ostringstream sink;
    try {
      verify::runVerify(options(d, "orphan"), sink);
    } catch (...) {
    }
    ::_exit(0);
  }
  const fs::path partial = out / "trials.partial.jsonl";
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  while (!(fs::exists(partial) && fs::file_size(partial, ec) > 0) && since(t0) < 10)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const std::vector<pid_t> before = processesWith("verify-worker", out.string());
  ::kill(runner, SIGKILL);
  ::waitpid(runner, nullptr, 0);
  std::vector<pid_t> after;
  for (int k = 0; k < 50; ++k) {  // up to 1 s for the kernel to deliver it
    after = processesWith("verify-worker", out.string());
    if (after.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  BOOST_TEST(before.size() == 1u);  // the job that never returns, in its worker
  BOOST_TEST(after.empty());
  for (pid_t p : after) ::kill(p, SIGKILL);  // leave nothing behind if the test failed
}

BOOST_AUTO_TEST_CASE(a_worker_refuses_bad_arguments) {
  for (const auto& [args, words] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--suite", "ci"}, "--job N and --row FILE are required"},
           {{"--suite", "ci", "--job", "x", "--row", "r"}, "--job 'x': expected a whole number"},
           {{"--bogus", "1"}, "unknown argument '--bogus'"},
           {{"--job"}, "--job needs a value"}}) {
    try {
      verify::runWorker(args);
      BOOST_ERROR("accepted " << words);
    } catch (const std::invalid_argument& e) {
      BOOST_TEST(std::string(e.what()).find(words) != std::string::npos, e.what());
    }
  }
}

int main(int argc, char** argv) {
  registerTestLaws();
  if (argc >= 2 && std::string(argv[1]) == "verify-worker") {
    try {
      return verify::runWorker(std::vector<std::string>(argv + 2, argv + argc));
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      return 2;
    }
  }
  return boost::unit_test::unit_test_main([] { return true; }, argc, argv);
}
