// Tests of the command line (apps/walker.cpp, apps/cli_*.cpp) and apps/plot.cpp as a user
// meets them: build/bin/walker run on bad input (zero-byte, deeply nested and unsafe files,
// a FIFO, /dev/zero, /dev/full, absurd options), each with a timeout so that a hang fails
// the test instead of hanging it.  Every case checks the exit status, the message and that
// no file was lost.
#include <boost/test/unit_test.hpp>

#include <unistd.h>

#include <sys/stat.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <walker/io/process.hpp>

#include "support/run_walker.hpp"

namespace io = walker::io;
namespace fs = std::filesystem;

namespace {

const fs::path kDir = fs::temp_directory_path() / ("walker_test_cli_" + std::to_string(::getpid()));

using walker::test::Run;

/// Runs build/bin/walker with `args` in kDir, killed (and failed) after `timeout` s.
Run runWalker(const std::vector<std::string>& args, double timeout = 60) {
  return walker::test::runWalkerIn(kDir, args, timeout);
}

/// runWalker under a file-size limit of 4 KiB (prlimit), for writes that fail half-way
/// like a full disk's.
Run runLimited(const std::vector<std::string>& args) {
  std::vector<std::string> argv{"/usr/bin/prlimit", "--fsize=4096", std::string(WALKER_BIN_DIR) + "/walker"};
  argv.insert(argv.end(), args.begin(), args.end());
  io::ProgramOptions o;
  o.working_dir = kDir;
  o.capture_output = true;
  o.timeout_seconds = 60;
  const io::ProgramResult r = io::runProgram(argv, o);
  BOOST_TEST_REQUIRE(r.started, r.describe());
  BOOST_TEST(!r.timed_out, "walker hung");
  BOOST_TEST(r.signal == 0, "walker died of signal " << r.signal << ":\n" << r.output);
  return {r.exit_code, r.output};
}

bool isCharacterDevice(const char* path) {
  struct stat st {};
  return ::stat(path, &st) == 0 && S_ISCHR(st.st_mode);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& p, const std::string& text) { std::ofstream(kDir / p, std::ios::binary) << text; }

struct Scratch {
  Scratch() {
    fs::remove_all(kDir);
    fs::create_directories(kDir);
  }
  ~Scratch() { fs::remove_all(kDir); }
};

}  // namespace

BOOST_FIXTURE_TEST_SUITE(cli, Scratch)

BOOST_AUTO_TEST_CASE(bad_morphology_files_end_with_a_message_and_status_2) {
  write("empty.json", "");
  CHECK_RUN(runWalker({"morphology", "validate", "empty.json"}), 2,
            "empty.json: 1 problem(s):\n  <document>: found <syntax error at byte 1>");
  write("n.json", std::string(100000, '[') + std::string(100000, ']'));
  CHECK_RUN(runWalker({"morphology", "validate", "n.json"}), 2,
            "found <arrays and objects nested 100000 levels deep");
  CHECK_RUN(runWalker({"simulate", "--morphology", "n.json"}), 2, "nested 100000 levels deep");
  BOOST_REQUIRE(::mkfifo((kDir / "fifo.json").c_str(), 0600) == 0);
  CHECK_RUN(runWalker({"morphology", "validate", "fifo.json"}, 20), 2,
            "<cannot read the file: it is a FIFO (named pipe), not a regular file>");
  CHECK_RUN(runWalker({"simulate", "--morphology", "fifo.json"}, 20), 2, "it is a FIFO");
  CHECK_RUN(runWalker({"morphology", "validate", "/dev/zero"}, 20), 2,
            "<cannot read the file: it is a character device, not a regular file>");
  CHECK_RUN(runWalker({"morphology", "validate", "."}), 2, "it is a directory");
  // A leg named "R,R" would corrupt the CSV header.
  Run shown = runWalker({"morphology", "show", "arachnid", "--json"});
  std::string text = shown.output;
  for (std::size_t at; (at = text.find("\"RR")) != std::string::npos;) text.replace(at, 3, "\"R,R");
  write("rr.json", text);
  CHECK_RUN(runWalker({"morphology", "validate", "rr.json"}), 2, "/legs/0/name: found \"R,R\"");
}

BOOST_AUTO_TEST_CASE(failed_writes_leave_the_old_file) {
  write("keep.json", "keep");
  CHECK_RUN(runWalker({"morphology", "write", "nosuch", "keep.json"}), 2, "unknown morphology preset");
  BOOST_TEST(slurp(kDir / "keep.json") == "keep");
  write("keep.urdf", "keep");
  write("bad.json", "{");
  CHECK_RUN(runWalker({"morphology", "export-urdf", "bad.json", "keep.urdf"}), 2, "bad.json: 1 problem(s)");
  BOOST_TEST(slurp(kDir / "keep.urdf") == "keep");
  CHECK_RUN(runWalker({"morphology", "write", "mammal", "my.json"}), 0, "wrote preset mammal to my.json");
  const std::string mine = slurp(kDir / "my.json");
  CHECK_RUN(runWalker({"morphology", "export-urdf", "my.json", "my.json"}), 2,
            "export-urdf: the output my.json is the input my.json");
  BOOST_TEST(slurp(kDir / "my.json") == mine);
  CHECK_RUN(runWalker({"morphology", "export-urdf", "my.json", "my.urdf"}), 0, "wrote my.urdf");
  BOOST_TEST(slurp(kDir / "my.urdf").find("<robot name=\"mammal\"") != std::string::npos);
  CHECK_RUN(runWalker({"morphology", "write", "mammal", "/dev/full"}), 1,
            "error: cannot write /dev/full: it is a character device, not a regular file");
  BOOST_TEST(isCharacterDevice("/dev/full"));
  // A write that fails half-way (a full disk; here the file-size limit, which fails alike)
  // is an error, and the old file stays.
  CHECK_RUN(runLimited({"morphology", "write", "mammal", "keep.json"}), 1,
            "error: cannot write keep.json: a write failed: File too large");
  BOOST_TEST(slurp(kDir / "keep.json") == "keep");
  CHECK_RUN(runWalker({"morphology", "export-urdf", "mammal", "nodir/x.urdf"}), 1,
            "cannot write nodir/x.urdf: cannot create a file in nodir");
  // Nothing but the files named above: no temporary file is left behind.
  int files = 0;
  for (const auto& e : fs::directory_iterator(kDir)) files += e.path().filename().string()[0] == '.';
  BOOST_TEST(files == 0);
}

BOOST_AUTO_TEST_CASE(simulate_checks_its_writes) {
  for (const char* device : {"/dev/full", "/dev/null"}) {
    const Run r = runWalker({"simulate", "--duration", "0.05", "--out", device});
    CHECK_RUN(r, 1, std::string("error: cannot write ") + device +
                        ": it is a character device, not a regular file");
    BOOST_TEST(!contains(r, "wrote"));
    BOOST_TEST(isCharacterDevice(device));
    BOOST_TEST(!fs::exists(std::string(device) + ".morphology.json"));
  }
  write("old.csv", "old");
  const Run full = runLimited({"simulate", "--duration", "0.5", "--out", "old.csv"});
  CHECK_RUN(full, 1, "error: cannot write old.csv: a write failed: File too large");
  BOOST_TEST(!contains(full, "wrote"));
  BOOST_TEST(slurp(kDir / "old.csv") == "old");
  CHECK_RUN(runWalker({"simulate", "--duration", "0.05", "--out", "nodir/run.csv"}), 1,
            "cannot write nodir/run.csv: cannot create a file in nodir");
  write("run.csv", "old");
  CHECK_RUN(runWalker({"simulate", "--duration", "0.05", "--out", "run.csv"}), 0, "wrote run.csv");
  const std::string csv = slurp(kDir / "run.csv");
  BOOST_TEST(csv.rfind("t,q_RR_hip_yaw,", 0) == 0);
  BOOST_TEST(std::count(csv.begin(), csv.end(), '\n') == 7);  // header, t = 0, 0.01, .., 0.05
}

// No command writes over one of its own inputs (compared by device and inode: a hard link
// or a symbolic link to the input is the input), and every input stays as it was.
BOOST_AUTO_TEST_CASE(outputs_onto_inputs_are_refused) {
  CHECK_RUN(runWalker({"morphology", "export-urdf", "mammal", "a.urdf"}), 0, "wrote a.urdf");
  const std::string urdf = slurp(kDir / "a.urdf");
  const std::string feet = "RR_tibia,FR_tibia,FL_tibia,RL_tibia";
  CHECK_RUN(runWalker({"model", "import-urdf", "a.urdf", "--feet", feet, "--out", "a.urdf"}), 2,
            "import-urdf: the output a.urdf is the input a.urdf");
  fs::create_symlink("a.urdf", kDir / "link.urdf");
  CHECK_RUN(runWalker({"model", "import-urdf", "a.urdf", "--feet", feet, "--out", "link.urdf"}), 2,
            "the output link.urdf is the input a.urdf");
  BOOST_TEST(slurp(kDir / "a.urdf") == urdf);

  CHECK_RUN(runWalker({"morphology", "write", "mammal", "m.json"}), 0, "wrote preset");
  const std::string morph = slurp(kDir / "m.json");
  CHECK_RUN(runWalker({"simulate", "--morphology", "m.json", "--duration", "0.02", "--out", "m.json"}),
            2, "simulate: the output m.json is the input m.json");
  fs::create_hard_link(kDir / "m.json", kDir / "run.morphology.json");
  CHECK_RUN(runWalker({"simulate", "--morphology", "m.json", "--duration", "0.02", "--out", "run.csv"}),
            2, "simulate: the output run.morphology.json is the input m.json");
  BOOST_TEST(slurp(kDir / "m.json") == morph);
  BOOST_TEST(!fs::exists(kDir / "run.csv"));
  fs::remove(kDir / "run.morphology.json");

  write("c.json", "{\"gains\": {\"K_P\": 2}}");
  CHECK_RUN(runWalker({"simulate", "--controller", "c.json", "--duration", "0.02", "--out", "c.json"}),
            2, "simulate: the output c.json is the input c.json");
  BOOST_TEST(slurp(kDir / "c.json") == "{\"gains\": {\"K_P\": 2}}");
  CHECK_RUN(runWalker({"simulate", "--duration", "0.02", "--out", "s.csv", "--animate", "s.csv"}), 2,
            "--animate s.csv is also the CSV or its morphology file");

  CHECK_RUN(runWalker({"simulate", "--duration", "0.02", "--out", "run.csv"}), 0, "wrote run.csv");
  const std::string csv = slurp(kDir / "run.csv");
  CHECK_RUN(runWalker({"animate", "run.csv", "--out", "run.csv"}), 2,
            "walker animate: the output run.csv is the input run.csv");
  CHECK_RUN(runWalker({"animate", "run.csv", "--out", "run.morphology.json"}), 2,
            "the output run.morphology.json is the input run.morphology.json");
  BOOST_TEST(slurp(kDir / "run.csv") == csv);
  CHECK_RUN(runWalker({"animate", "run.csv", "--out", "/dev/full"}), 2,
            "walker animate: cannot write /dev/full: it is a character device");
  BOOST_TEST(isCharacterDevice("/dev/full"));
}

// verify refuses a JUnit target that is no file before it runs anything, and a second run
// into a directory that a run is writing.
BOOST_AUTO_TEST_CASE(verify_refuses_devices_before_running) {
  const Run r = runWalker({"verify", "--suite", "ci", "--junit", "/dev/full", "--out", "v"}, 30);
  CHECK_RUN(r, 1, "cannot write /dev/full: it is a character device, not a regular file");
  BOOST_TEST(isCharacterDevice("/dev/full"));
  BOOST_TEST(!contains(r, "walker verify: suite ci"));  // refused before the first job
}

BOOST_AUTO_TEST_CASE(a_contact_feedback_law_on_rigid_feet_is_refused_in_continuous_mode) {
  // (8) cancels h_j: on rigid feet the reactions depend on its torque (docs/theory.md
  // section 8.6).  Refused by name with exit 2 before anything runs; sampled, it runs.
  CHECK_RUN(runWalker({"simulate", "--law", "eq8", "--mechanics", "rigid-feet", "--duration", "0.01"}),
            2, "law 'eq8' in continuous mode on rigid feet: it feeds the contact forces back");
  CHECK_RUN(runWalker({"simulate", "--law", "eq27", "--mode", "continuous", "--mechanics",
                       "rigid-feet", "--duration", "0.01"}),
            2, "law 'eq27' in continuous mode on rigid feet");
  CHECK_RUN(runWalker({"simulate", "--law", "eq2", "--mechanics", "rigid-feet", "--duration", "0.05"}),
            0, "energy balance");
}

BOOST_AUTO_TEST_CASE(simulate_exit_status_follows_its_checks) {
  // The fixed-step integrator does not follow --accuracy, so at 1e-12 its energy drift
  // exceeds the tolerance 10 x accuracy x 1 J that the summary prints.
  const Run r = runWalker({"simulate", "--integrator", "semi-explicit-euler2", "--accuracy", "1e-12",
                        "--duration", "0.1"});
  CHECK_RUN(r, 1, "EXCEEDED");
  BOOST_TEST(contains(r, "FAILED: the energy balance EXCEEDED the tolerance (exit status 1)"));
  CHECK_RUN(runWalker({"simulate", "--duration", "0.05"}), 0, ") ok");
}

BOOST_AUTO_TEST_CASE(absurd_options_are_refused) {
  CHECK_RUN(runWalker({"simulate", "--mode", "sampled", "--rate", "1e12"}), 2,
            "error: --rate 1e+12: expected a number in [1, 1e+06] (Hz)");
  CHECK_RUN(runWalker({"simulate", "--duration", "1e9"}), 2,
            "error: --duration 1e+09: expected a number in [0.001, 10000] (s)");
  CHECK_RUN(runWalker({"simulate", "--duration", "1e-300"}), 2,
            "error: --duration 1e-300: expected a number in [0.001, 10000] (s)");
  CHECK_RUN(runWalker({"simulate", "--gait", "crawl", "--period", "1e-9"}), 2,
            "GaitParams.period = 1e-09: must be in [0.1, 1e4] s");
  CHECK_RUN(runWalker({"simulate", "--max-wall", "0"}), 2,
            "error: --max-wall 0: expected a number in (0, 604800] (s, a week)");
  // The wall budget holds: a 100 s run given half a second stops there, exit status 1.
  CHECK_RUN(runWalker({"simulate", "--duration", "100", "--max-wall", "0.5", "--quiet"}), 1,
            "STOPPED: wall-time budget of 0.5");
  CHECK_RUN(runWalker({"verify", "--laws", "eq22,eq22"}), 2,
            "error: --laws eq22,eq22: eq22 is listed twice");
  // The option the version-mismatch message advises exists (here it gets to the directories).
  CHECK_RUN(runWalker({"verify", "merge", "nodir1", "nodir2", "--out", "m", "--allow-version-mismatch"}),
            2, "error: nodir1: no trials.jsonl (is this a run directory?)");
  CHECK_RUN(runWalker({"simulate", "--accuracy", "0.9"}), 2, "error: --accuracy 0.9: expected a number in");
  CHECK_RUN(runWalker({"simulate", "--plot", "figs"}), 2, "--plot needs --out");
  CHECK_RUN(runWalker({"verify", "--trials", "-5"}), 2,
            "error: --trials -5: expected an integer in [0, 100000] (per family)");
  for (const char* shard : {"0/4x", "1/2/3", "4/4", "-1/4", "/4", "0/"})
    CHECK_RUN(runWalker({"verify", "--shard", shard}), 2,
              "error: --shard '" + std::string(shard) + "': expected i/K");
  CHECK_RUN(runWalker({"verify", "--threads", "0"}), 2, "error: --threads 0: expected an integer >= 1");
  CHECK_RUN(runWalker({"verify", "--seed", "-5"}), 2,
            "error: --seed '-5': expected a whole number in [0, 18446744073709551615]");
  CHECK_RUN(runWalker({"simulate", "--seed", "18446744073709551616"}), 2, "error: --seed '18446744073709551616'");
  CHECK_RUN(runWalker({"verify", "--trials", "100000"}), 2, "jobs: expected at most 1e6");
  write("acc.json", R"({"name": "x"})");
  CHECK_RUN(runWalker({"verify", "--suite", "acc.json"}), 2, "acc.json: ");
}

// Nothing read from a file reaches a shell or a gnuplot command: a trajectory whose leg
// name carries gnuplot's system() (in every column of that leg, so that the CSV is
// otherwise complete) is refused before any script is written.  The same CSV with its
// own names plots (gnuplot run without a shell, in the output directory).
BOOST_AUTO_TEST_CASE(plot_labels_from_a_csv_cannot_run_commands) {
  CHECK_RUN(runWalker({"simulate", "--duration", "0.05", "--out", "run.csv"}), 0, "wrote run.csv");
  const std::string csv = slurp(kDir / "run.csv");
  const fs::path marker = kDir / "pwned";
  const std::string evil = "x');system('touch " + marker.string() + "');('";
  std::string header = csv.substr(0, csv.find('\n'));
  for (std::size_t at; (at = header.find("RR_")) != std::string::npos;)
    header.replace(at, 2, evil);
  write("evil.csv", header + csv.substr(csv.find('\n')));
  CHECK_RUN(runWalker({"plot", "evil.csv", "--out", "figs"}), 2, ": expected a name of 1 to 64 characters");
  BOOST_TEST(!fs::exists(marker));
  BOOST_TEST(!fs::exists(kDir / "figs"));

  // gnuplot (gnuplot-nox) is a required package (tools/bootstrap.sh): the figures are drawn.
  BOOST_TEST_REQUIRE(!io::findProgram("gnuplot").empty(), "gnuplot not found: install gnuplot-nox");
  CHECK_RUN(runWalker({"plot", "run.csv", "--out", "figs"}, 120), 0, "figs/fig03_tracking_rear_right.png");
  BOOST_TEST(fs::file_size(kDir / "figs" / "fig03_tracking_rear_right.png") > 0u);
  BOOST_TEST(fs::exists(kDir / "figs" / "fig05_grf_right.gp"));
}

// A robot model file (here minipup.urdf imported) is held to the morphology's rules: a joint
// named "FL,knee" would split simulate's CSV header, a foot of a micrometre would sink the
// robot to 1e99 m under the ground, a second "mass" would silently win.  Each exits 2 naming
// the path, and simulate leaves an existing --out CSV as it was.
BOOST_AUTO_TEST_CASE(robot_files_follow_the_morphology_rules) {
  CHECK_RUN(runWalker({"model", "import-urdf", std::string(WALKER_SOURCE_DIR) + "/tests/data/minipup.urdf",
                       "--feet", "FL_foot,FR_foot,RR_foot,RL_foot", "--out", "pup.json"}),
            0, "robot minipup: 13 bodies, 12 joints");
  const std::string good = slurp(kDir / "pup.json");
  CHECK_RUN(runWalker({"morphology", "validate", "pup.json"}), 0, "pup.json: valid");
  auto edited = [&](const std::string& from, const std::string& to, bool all) {
    std::string text = good;
    for (std::size_t at = text.find(from); at != std::string::npos; at = all ? text.find(from, at + to.size()) : std::string::npos)
      text.replace(at, from.size(), to);
    BOOST_TEST(text != good, from);
    return text;
  };
  write("comma.json", edited("\"FL_knee\"", "\"FL,knee\"", true));
  CHECK_RUN(runWalker({"morphology", "validate", "comma.json"}), 2,
            "/bodies/3/joint/name: found \"FL,knee\", expected a name of 1 to 64 characters");
  write("run.csv", "t,earlier\n");
  CHECK_RUN(runWalker({"simulate", "--morphology", "comma.json", "--duration", "0.1", "--out", "run.csv"}), 2,
            "FL,knee");
  BOOST_TEST(slurp(kDir / "run.csv") == "t,earlier\n");
  // The first foot's radius (the bodies' shapes, which come before the feet, have radii too).
  std::string tiny = good;
  const std::size_t foot = tiny.find("\"radius\": 0.012", tiny.find("\"feet\""));
  BOOST_TEST_REQUIRE(foot != std::string::npos);
  tiny.replace(foot, 15, "\"radius\": 1e-06");
  write("tiny.json", tiny);
  CHECK_RUN(runWalker({"morphology", "validate", "tiny.json"}), 2, "/feet/0/radius: found 1e-06, expected a foot radius R");
  CHECK_RUN(runWalker({"morphology", "validate", "tiny.json"}), 2, "Hertz's d = (3 m g / (4 E* sqrt(R)))^(2/3) = ");
  write("dup.json", edited("\"mass\": ", "\"mass\": 501, \"mass\": ", false));
  CHECK_RUN(runWalker({"morphology", "validate", "dup.json"}), 2, "/bodies/0/mass: found <a second \"mass\">");
}

// A suite of 4 short jobs: laws eq22 and eq25, 2 trials each (jobs 0, 1: eq22; 2, 3: eq25).
const char* kTinySuite = R"({
  "name": "cli-tiny", "master_seed": 7, "morphology": "arachnid", "laws": ["eq22", "eq25"],
  "run": {"duration": 0.03, "output_interval": 0.01, "integrator": "rk-merson",
          "accuracy": 1e-06, "mode": "sampled", "rate_hz": 4000, "pss": "regularized",
          "eps": 0.01, "pss_budget": 0, "law36_budget": 1.5, "max_steps": 2000000,
          "max_wall_seconds": 60},
  "families": [{"name": "stance", "trials": 2, "joint_range": 0.05, "tilt_deg": 3,
                "base_speed": 0.1, "base_rate": 0.3, "joint_rate": 1.0, "lift": [0, 0]}],
  "tracking": {"amplitude": 0.05, "frequency": [0.5, 1.5]},
  "gas": {"e_tol": 0.02, "u_tol": 0.05},
  "expect": {"literal": [], "gas": []},
  "convergence": {"laws": [], "trials": 1, "duration": 0.03, "eps": [0.01],
                  "eps_integrator": "cpodes", "eps_accuracy": 1e-08, "rates": [4000],
                  "rate_pss": "paper", "rate_integrator": "rk-merson", "rate_accuracy": 1e-06}
})";

Run verifyTiny(std::vector<std::string> args) {
  std::vector<std::string> argv{"verify", "--suite", "tiny.json", "--threads", "1", "--quiet"};
  argv.insert(argv.end(), args.begin(), args.end());
  return runWalker(argv, 120);
}

/// A row's text re-signed after an edit, as anyone can: FNV-1a 64 of the text before the
/// checksum key, closed by its brace.
std::string resign(const std::string& row) {
  std::string text = row.substr(0, row.rfind(",\"checksum\":\""));
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text + "}") h = (h ^ c) * 1099511628211ULL;
  char sum[17];
  std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(h));
  return text + ",\"checksum\":\"" + sum + "\"}";
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  BOOST_TEST_REQUIRE(at != std::string::npos, from << " not in " << s);
  return s.replace(at, from.size(), to);
}

// Shards run with other options than each other are refused by merge (exit 2), naming the
// shard, the file, the row and the option; shards of one plan merge.
BOOST_AUTO_TEST_CASE(merge_refuses_shards_of_different_plans, *boost::unit_test::label("slow")) {
  write("tiny.json", kTinySuite);
  CHECK_RUN(verifyTiny({"--laws", "eq22", "--shard", "0/2", "--out", "s0"}), 0, "Wrote s0/trials.jsonl");
  BOOST_TEST(fs::exists(kDir / "s0" / "plan.json"));
  CHECK_RUN(verifyTiny({"--laws", "eq25", "--shard", "1/2", "--out", "s1"}), 0, "Wrote s1");
  const Run laws = runWalker({"verify", "merge", "s0", "s1", "--out", "m"});
  CHECK_RUN(laws, 2, "shard 1/2 (s1/trials.jsonl) row 1: law eq25, but the plan's job 1 is law eq22");
  BOOST_TEST(contains(laws, "the shards were run with different --laws"), laws.output);
  BOOST_TEST(!fs::exists(kDir / "m" / "trials.jsonl"));

  CHECK_RUN(verifyTiny({"--laws", "eq22", "--morphology", "mammal", "--shard", "1/2", "--out", "s2"}),
            0, "Wrote s2");
  const Run morph = runWalker({"verify", "merge", "s0", "s2", "--out", "m"});
  CHECK_RUN(morph, 2, "shard 1/2 (s2/trials.jsonl) row 1: plan ");
  BOOST_TEST(contains(morph, "the shards were run with different --morphology"), morph.output);
  BOOST_TEST(!fs::exists(kDir / "m" / "trials.jsonl"));

  CHECK_RUN(verifyTiny({"--laws", "eq22", "--shard", "1/2", "--out", "s3"}), 0, "Wrote s3");
  CHECK_RUN(runWalker({"verify", "merge", "s0", "s3", "--out", "m"}), 0, "merged 2 rows into m");
  BOOST_TEST(fs::exists(kDir / "m" / "plan.json"));

  // The plan is recomputed from the suite: a suite changed since the shards ran is refused;
  // a suite that is not there to load is a warning.
  write("tiny.json", replaced(kTinySuite, "\"rate_hz\": 4000, \"pss\"", "\"rate_hz\": 2000, \"pss\""));
  const Run changed = runWalker({"verify", "merge", "s0", "s3", "--out", "m2"});
  CHECK_RUN(changed, 2, "but the plan recomputed from its suite and options is ");
  BOOST_TEST(contains(changed, "(job 0's rate_hz is 2000.0, not 4000.0)"), changed.output);
  BOOST_TEST(!fs::exists(kDir / "m2" / "trials.jsonl"));
  fs::remove(kDir / "tiny.json");
  const Run moved = runWalker({"verify", "merge", "s0", "s3", "--out", "m2"});
  CHECK_RUN(moved, 0, "warning: the plan was not recomputed from its suite (");
  BOOST_TEST(contains(moved, "merged 2 rows into m2"), moved.output);
}

// --resume checks the plan and the rows before any job runs: another shard, other options,
// a job given twice and a forged row (re-signed: the checksum is no signature) are refused
// with exit 2 and the files left as they were; a finished run is left alone.
BOOST_AUTO_TEST_CASE(resume_checks_the_plan_before_running, *boost::unit_test::label("slow")) {
  write("tiny.json", kTinySuite);
  CHECK_RUN(verifyTiny({"--out", "r"}), 0, "Wrote r/trials.jsonl");
  const std::string rows = slurp(kDir / "r" / "trials.jsonl");
  const std::string timing = slurp(kDir / "r" / "timing.jsonl");
  BOOST_TEST_REQUIRE(lines(rows).size() == 4u);

  const Run done = verifyTiny({"--resume", "--out", "r"});
  CHECK_RUN(done, 0, "nothing to resume: all 4 jobs are done (r/trials.jsonl)");
  BOOST_TEST(!contains(done, "walker verify: suite"));
  BOOST_TEST(slurp(kDir / "r" / "trials.jsonl") == rows);
  BOOST_TEST(slurp(kDir / "r" / "timing.jsonl") == timing);

  CHECK_RUN(verifyTiny({"--resume", "--shard", "1/2", "--out", "r"}), 2,
            "--resume --shard 1/2: r/plan.json is the plan of shard 0/1");
  CHECK_RUN(verifyTiny({"--resume", "--laws", "eq22", "--out", "r"}), 2,
            "r/plan.json is another plan");
  BOOST_TEST(slurp(kDir / "r" / "trials.jsonl") == rows);

  // An interrupted run's partial file with jobs 0 and 2, then job 0 again.
  const auto row = lines(rows);
  fs::remove(kDir / "r" / "trials.jsonl");
  const std::string dup = row[0] + "\n" + row[2] + "\n" + row[0] + "\n";
  write("r/trials.partial.jsonl", dup);
  const Run twice = verifyTiny({"--resume", "--out", "r"});
  CHECK_RUN(twice, 2, "job 0 twice: r/trials.partial.jsonl:1 and r/trials.partial.jsonl:3");
  BOOST_TEST(!contains(twice, "walker verify: suite"));  // before the first job
  BOOST_TEST(slurp(kDir / "r" / "trials.partial.jsonl") == dup);
  BOOST_TEST(!fs::exists(kDir / "r" / "trials.jsonl"));

  const std::vector<std::pair<std::string, std::string>> forged{
      {resign(replaced(row[2], "\"law\":\"eq25\"", "\"law\":\"pd\"")),
       "r/trials.partial.jsonl:2: law pd, but the plan's job 2 is law eq25"},
      {resign(replaced(row[2], "\"trial\":0", "\"trial\":1")),
       "r/trials.partial.jsonl:2: trial 1, but the plan's job 2 is trial 0"},
      {resign(replaced(row[2], "\"integrator\":\"rk-merson\"", "\"integrator\":\"rk-merson-fixed\"")),
       "integrator rk-merson-fixed, but the plan's job 2 is integrator rk-merson"},
      {resign(replaced(row[2], "\"accuracy\":1e-06", "\"accuracy\":1.0")),
       "accuracy 1.0, but the plan's job 2 is accuracy 1e-06"},
      {resign(replaced(row[2], "\"study\":\"main\"", "\"study\":\"eps\"")),
       "study eps, but the plan's job 2 is study main"},
      {resign(replaced(row[2], "{\"job\":2,", "{\"job\":2,\"extra\":1,")),
       "r/trials.partial.jsonl:2: key \"extra\" is not one the runner writes here"},
      {resign(replaced(row[2], "{\"job\":2,", "{\"job\":2,\"law\":\"eq22\",")),
       "r/trials.partial.jsonl:2: /law: found <a second \"law\">"},
  };
  for (const auto& [text, expected] : forged) {
    const std::string partial = row[0] + "\n" + text + "\n" + row[1] + "\n";
    write("r/trials.partial.jsonl", partial);
    const Run r = verifyTiny({"--resume", "--out", "r"});
    CHECK_RUN(r, 2, expected);
    BOOST_TEST(!contains(r, "walker verify: suite"));
    BOOST_TEST(slurp(kDir / "r" / "trials.partial.jsonl") == partial);
  }

  // The rows of jobs 0 and 2 kept, jobs 1 and 3 run: the rows of the whole run again.
  write("r/trials.partial.jsonl", row[0] + "\n" + row[2] + "\n");
  CHECK_RUN(verifyTiny({"--resume", "--out", "r"}), 0, "walker verify: suite cli-tiny, 2 jobs");
  BOOST_TEST(slurp(kDir / "r" / "trials.jsonl") == rows);
}

// verify --controller: the gains of every job, written in every row, the summary and
// report.md and part of the plan (a merge of shards run with other gains is refused,
// naming --controller); a bad controller file is refused before any job runs, naming the
// field.  The suite's "controller" key does the same, by a path relative to the suite
// file or inline.
BOOST_AUTO_TEST_CASE(verify_controller_sets_the_gains_of_every_job, *boost::unit_test::label("slow")) {
  write("tiny.json", kTinySuite);
  write("stiff.json", R"({"gains": {"K_P": 3.5, "K_D": 0.25}})");
  const Run stiff = verifyTiny({"--laws", "eq22", "--controller", "stiff.json", "--out", "g1"});
  CHECK_RUN(stiff, 0, "gains: K_P 3.5, K_D 0.25, K_j 0.001, K_F 0.001, K_c 0.001");
  for (const std::string& row : lines(slurp(kDir / "g1" / "trials.jsonl")))
    BOOST_TEST(row.find("\"gains\":\"K_P 3.5, K_D 0.25, K_j 0.001,") != std::string::npos, row);
  BOOST_TEST(slurp(kDir / "g1" / "report.md").find("Gains: K_P 3.5, K_D 0.25,") != std::string::npos);
  BOOST_TEST(slurp(kDir / "g1" / "summary.json").find("\"gains\": \"K_P 3.5, K_D 0.25,") !=
             std::string::npos);
  BOOST_TEST(slurp(kDir / "g1" / "plan.json").find("\"gains\":\"K_P 3.5, K_D 0.25,") !=
             std::string::npos);
  const Run plain = verifyTiny({"--laws", "eq22", "--out", "g0"});
  CHECK_RUN(plain, 0, "gains: K_P 2.0, K_D 0.05, K_j 0.001, K_F 0.001, K_c 0.001");

  // Shards with and without the controller file: refused, naming --controller.
  CHECK_RUN(verifyTiny({"--laws", "eq22", "--shard", "0/2", "--out", "h0"}), 0, "Wrote h0");
  CHECK_RUN(verifyTiny({"--laws", "eq22", "--shard", "1/2", "--controller", "stiff.json", "--out", "h1"}),
            0, "Wrote h1");
  const Run merged = runWalker({"verify", "merge", "h0", "h1", "--out", "hm"});
  CHECK_RUN(merged, 2, "the shards were run with different --controller");
  BOOST_TEST(contains(merged, "gains K_P 3.5, K_D 0.25"), merged.output);
  BOOST_TEST(!fs::exists(kDir / "hm" / "trials.jsonl"));
  // --resume with other gains is another plan.
  CHECK_RUN(verifyTiny({"--laws", "eq22", "--resume", "--controller", "stiff.json", "--out", "g0"}), 2,
            "g0/plan.json is another plan");

  // A bad controller file: exit 2, the field and the value named, nothing run.
  write("bad.json", R"({"gains": {"K_P": -1}})");
  const Run bad = verifyTiny({"--controller", "bad.json", "--out", "gb"});
  CHECK_RUN(bad, 2, "bad.json: 1 problem(s) in the controller file");
  BOOST_TEST(contains(bad, "/gains/K_P: found -1.0, expected a number in (0, 10000] (N m/rad)"), bad.output);
  BOOST_TEST(!contains(bad, "walker verify: suite"));
  write("twelve.json", R"({"gains": {"K_D": [1, 2]}})");
  CHECK_RUN(verifyTiny({"--controller", "twelve.json", "--out", "gb"}), 2,
            "/gains/K_D: found [1,2], expected a number or an array of 14 numbers");
  CHECK_RUN(verifyTiny({"--controller", "nothing.json", "--out", "gb"}), 2, "nothing.json");

  // The suite's "controller": a path relative to the suite file, or inline.
  fs::create_directories(kDir / "suites");
  write("suites/gains.json", R"({"gains": {"K_P": 4}})");
  write("suites/rel.json", replaced(kTinySuite, "\"laws\": [\"eq22\", \"eq25\"],",
                                    "\"laws\": [\"eq22\"], \"controller\": \"gains.json\","));
  CHECK_RUN(runWalker({"verify", "--suite", "suites/rel.json", "--threads", "1", "--quiet", "--out", "g2"}, 120),
            0, "gains: K_P 4.0, K_D 0.05,");
  write("inline.json", replaced(kTinySuite, "\"laws\": [\"eq22\", \"eq25\"],",
                                "\"laws\": [\"eq22\"], \"controller\": {\"gains\": {\"K_D\": 0.08}},"));
  CHECK_RUN(runWalker({"verify", "--suite", "inline.json", "--threads", "1", "--quiet", "--out", "g3"}, 120),
            0, "gains: K_P 2.0, K_D 0.08,");
  // --controller replaces the suite's.
  CHECK_RUN(runWalker({"verify", "--suite", "inline.json", "--controller", "stiff.json", "--threads", "1",
                       "--quiet", "--out", "g4"}, 120),
            0, "gains: K_P 3.5, K_D 0.25,");
  write("inline-bad.json", replaced(kTinySuite, "\"laws\": [\"eq22\", \"eq25\"],",
                                    "\"laws\": [\"eq22\"], \"controller\": {\"gains\": {\"K_Q\": 1}},"));
  CHECK_RUN(runWalker({"verify", "--suite", "inline-bad.json", "--out", "g5"}), 2,
            "inline-bad.json /controller: 1 problem(s) in the controller file:\n  /gains/K_Q: found 1");
  write("nofile.json", replaced(kTinySuite, "\"laws\": [\"eq22\", \"eq25\"],",
                                "\"laws\": [\"eq22\"], \"controller\": \"missing.json\","));
  CHECK_RUN(runWalker({"verify", "--suite", "nofile.json", "--out", "g6"}), 2, "/controller: found \"missing.json\"");
  write("num.json", replaced(kTinySuite, "\"laws\": [\"eq22\", \"eq25\"],",
                             "\"laws\": [\"eq22\"], \"controller\": 5,"));
  CHECK_RUN(runWalker({"verify", "--suite", "num.json", "--out", "g7"}), 2, "/controller: found 5");
}

BOOST_AUTO_TEST_SUITE_END()
