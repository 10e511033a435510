// Tests of apps/plugins.cpp and `walker --plugin`: the example plugin (examples/consumer/
// my_law.cpp) loads, registers my_law in the host's table with its origin, evaluates as the
// law it packs, and runs through simulate, verify and verify merge; every broken plugin
// (tests/plugins/test_plugin.cpp) is refused with a message naming the file and the fault.
#include <boost/test/unit_test.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <walker/apps/plugins.hpp>
#include <walker/controller/law_table.hpp>
#include <walker/controller/version.hpp>
#include <walker/io/process.hpp>

#include "../examples/consumer/damped_gravity.hpp"
#include "support/run_walker.hpp"

using namespace walker;
namespace fs = std::filesystem;

namespace {

std::string errorOf(const std::string& path) {
  try {
    apps::loadPlugin(path);
  } catch (const apps::PluginError& e) {
    return e.what();
  }
  return "(loaded)";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

const fs::path kDir =
    fs::temp_directory_path() / ("walker_test_plugins_" + std::to_string(::getpid()));

using walker::test::Run;

Run runWalker(const std::vector<std::string>& args, double timeout = 300) {
  return walker::test::runWalkerIn(kDir, args, timeout);
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_example_plugin_registers_its_law_in_the_hosts_table) {
  const apps::LoadedPlugin p = apps::loadPlugin(MY_LAW_PLUGIN);
  BOOST_TEST(p.name == "my_law");
  BOOST_TEST(p.version == "1.0");
  BOOST_TEST_REQUIRE(p.laws.size() == 1u);
  const control::LawEntry& e = control::lawEntry(p.laws[0]);
  BOOST_TEST(e.name == "my_law");
  BOOST_TEST(!e.builtin);
  BOOST_TEST(e.origin == std::string("registered by plugin my_law 1.0 (") + MY_LAW_PLUGIN + ")");
  BOOST_TEST(std::string(e.info.claim.literal) == "dQ <= W_c");
  BOOST_TEST(static_cast<bool>(e.reference));
  BOOST_TEST((control::parseLawId("my_law") == p.laws[0]));

  // The plugin's law evaluates as the law it packs, evaluated here from the same header.
  const int n = 14;
  control::Measurement m(n, 4);
  for (int k = 0; k < n; ++k) {
    m.q[k] = 0.01 * k;
    m.qdot[k] = 0.1 - 0.02 * k;
  }
  m.q_des.setZero();
  m.qdot_des.setZero();
  m.mass = 1.2;
  m.v_c = Eigen::Vector3d(0.01, 0, 0.02);
  control::LawParams params;
  params.id = p.laws[0];
  params.gains = control::Gains::defaults(n);
  control::Evaluation theirs(n), ours(n);
  e.evaluate(params, m, control::LawState{}, theirs);
  damped_gravity::evaluate(params, m, control::LawState{}, ours);
  BOOST_TEST((theirs.tau - ours.tau).cwiseAbs().maxCoeff() == 0.0);
  BOOST_TEST(theirs.sigma == ours.sigma);

  // Loaded twice: its law is taken.
  const std::string twice = errorOf(MY_LAW_PLUGIN);
  BOOST_TEST(contains(twice, "plugin my_law failed to register its laws: registerLaw 'my_law': "
                             "a law of that name is already registered"),
             twice);
}

BOOST_AUTO_TEST_CASE(broken_plugins_are_refused_naming_the_fault) {
  const std::string missing = errorOf("/nonexistent/libx.so");
  BOOST_TEST(missing == "--plugin /nonexistent/libx.so: No such file or directory");
  BOOST_TEST(errorOf("/tmp") == "--plugin /tmp: not a regular file");
  const fs::path text = fs::temp_directory_path() / ("walker_plugin_text_" + std::to_string(::getpid()));
  std::ofstream(text) << "not a library";
  BOOST_TEST(contains(errorOf(text.string()), "--plugin " + text.string() + ": cannot load it: "));
  fs::remove(text);

  BOOST_TEST(contains(errorOf(TEST_PLUGIN_not_a_plugin),
                      "not a walker plugin: it has no walker_plugin_fingerprint"));
  const std::string version = errorOf(TEST_PLUGIN_other_version);
  BOOST_TEST(contains(version, "built for another walker: version 0.0.0-other in the plugin, " +
                                   std::string(WALKER_CONTROL_VERSION) + " here"),
             version);
  const std::vector<std::string> names = control::lawNames();  // nothing of it registered
  BOOST_TEST((std::find(names.begin(), names.end(), "other_version_law") == names.end()));
  BOOST_TEST(contains(errorOf(TEST_PLUGIN_bad_law),
                      "plugin bad_law failed to register its laws: registerLaw 'bad name': "
                      "expected a safe name"));
  BOOST_TEST(contains(errorOf(TEST_PLUGIN_no_law), "plugin no_law registered no law"));
  BOOST_TEST(contains(errorOf(TEST_PLUGIN_throws),
                      "plugin throws failed to register its laws: cannot find its configuration"));
  BOOST_TEST(contains(errorOf(TEST_PLUGIN_unsafe_name), "its name '../evil' is not a safe name"));
}

// Through the walker command: simulate, a small suite, its merge; a merge without the
// plugin says which plugin its rows need.
BOOST_AUTO_TEST_CASE(the_walker_command_runs_and_merges_a_plugins_law) {
  fs::remove_all(kDir);
  fs::create_directories(kDir);
  const std::string plugin = MY_LAW_PLUGIN;
  Run r = runWalker({"--plugin", plugin, "simulate", "--law", "my_law", "--duration", "0.2"});
  BOOST_TEST(r.status == 0, r.output);
  BOOST_TEST(contains(r.output, "walker: plugin my_law 1.0 (" + plugin + "): law my_law"), r.output);
  BOOST_TEST(contains(r.output, "law my_law"), r.output);

  r = runWalker({"simulate", "--law", "my_law", "--duration", "0.2"});
  BOOST_TEST(r.status == 2, r.output);

  r = runWalker({"--plugin", "/nonexistent/libx.so", "simulate"});
  BOOST_TEST(r.status == 2, r.output);
  BOOST_TEST(contains(r.output, "error: --plugin /nonexistent/libx.so: No such file or directory"));
  r = runWalker({"--plugin", TEST_PLUGIN_bad_law, "simulate"});
  BOOST_TEST(r.status == 2, r.output);

  // Two shards of a small suite of my_law, merged.
  std::ofstream(kDir / "suite.json") << R"({
  "name": "plugin", "master_seed": 7, "morphology": "arachnid", "laws": ["my_law"],
  "run": {"duration": 0.3, "output_interval": 0.01, "integrator": "rk-merson",
          "accuracy": 1e-6, "mode": "sampled", "rate_hz": 4000, "pss": "regularized",
          "eps": 0.01, "pss_budget": 0, "law36_budget": 1.5,
          "max_steps": 2000000, "max_wall_seconds": 120},
  "families": [{"name": "stance", "trials": 2, "joint_range": 0.05, "tilt_deg": 3,
                "base_speed": 0.1, "base_rate": 0.3, "joint_rate": 1.0, "lift": [0, 0]}],
  "tracking": {"amplitude": 0.05, "frequency": [0.5, 1.5]},
  "gas": {"e_tol": 0.02, "u_tol": 0.05},
  "expect": {"literal": [], "gas": []},
  "convergence": {"laws": [], "trials": 1, "duration": 0.3, "eps": [], "eps_integrator": "cpodes",
                  "eps_accuracy": 1e-8, "rates": [], "rate_pss": "paper",
                  "rate_integrator": "rk-merson", "rate_accuracy": 1e-6}
})";
  for (const char* shard : {"0/2", "1/2"}) {
    r = runWalker({"--plugin", plugin, "verify", "--suite", "suite.json", "--shard", shard,
                "--quiet", "--out", std::string("s") + shard[0]});
    BOOST_TEST(r.status == 0, r.output);
  }
  std::ifstream rows(kDir / "s0" / "trials.jsonl");
  std::string first;
  std::getline(rows, first);
  BOOST_TEST(contains(first, "\"law_origin\":\"registered by plugin my_law 1.0 (" + plugin + ")\""),
             first);
  r = runWalker({"--plugin", plugin, "verify", "merge", "s0", "s1", "--out", "merged"});
  BOOST_TEST(r.status == 0, r.output);
  BOOST_TEST(contains(r.output, "merged 2 rows"), r.output);
  r = runWalker({"verify", "merge", "s0", "s1", "--out", "merged2"});
  BOOST_TEST(r.status == 2, r.output);
  BOOST_TEST(contains(r.output, "the row's law is registered by plugin my_law 1.0"), r.output);
  BOOST_TEST(contains(r.output, "load it with walker --plugin PATH.so"), r.output);
  fs::remove_all(kDir);
}
