// Tests of verification/suite/suite.cpp's reading and validation: the compiled-in suites load,
// and every absurd value (a rate of 1e9 Hz, a duration of 1e9 s, a step budget of 1e30,
// an accuracy of 0.9, negative trials, unsafe names, deep nesting, a FIFO) is refused
// with its JSON path, the value and what was expected.
#include <boost/test/unit_test.hpp>

#include <unistd.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>

#include <walker/controller/laws.hpp>
#include <walker/verification/suite/suite.hpp>
#include <walker/verification/suite/trial_row.hpp>

using namespace walker;
using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

namespace {

Json ciDocument() { return Json::parse(verify::loadSuiteText("ci")); }

/// The message parseSuite throws for `text` (fails the test if it parses).
std::string errorOf(const std::string& text, const std::string& source = "bad.json") {
  try {
    verify::parseSuite(text, source);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  BOOST_FAIL("accepted the suite");
  return "";
}

/// One edit of the ci suite and the one problem line it must give.
struct Case {
  const char* what;
  std::function<void(Json&)> edit;
  std::string line;  ///< "<path>: found <value>, expected <what>"
};

void checkSingleProblem(const Case& c) {
  BOOST_TEST_CONTEXT(c.what) {
    Json j = ciDocument();
    c.edit(j);
    BOOST_TEST(errorOf(j.dump()) == "bad.json: 1 problem(s) in the suite file:\n  " + c.line);
  }
}

const std::string kAccuracy =
    "a number in [1e-14, 0.0001] (the gating tolerance 10 x accuracy x 1 J must stay below "
    "1% of the walker's m g h, about 0.9 J)";

}  // namespace

BOOST_AUTO_TEST_CASE(compiled_in_suites_load) {
  for (const std::string& name : verify::suiteNames()) {
    BOOST_TEST_CONTEXT(name) {
      const verify::Suite s = verify::loadSuite(name);
      BOOST_TEST(s.name == name);
      BOOST_TEST(verify::plannedJobCount(s) == static_cast<double>(verify::planJobs(s).size()));
    }
  }
  const std::string file = std::string(WALKER_SOURCE_DIR) + "/verification/suites/full.json";
  BOOST_TEST(verify::loadSuite(file).name == "full");
}

BOOST_AUTO_TEST_CASE(an_unknown_suite_name_lists_every_compiled_in_suite) {
  BOOST_TEST_REQUIRE(verify::suiteNames().size() == 3u);
  for (const auto& load : std::vector<std::function<void()>>{
           [] { verify::loadSuiteText("no-such-suite"); },
           [] { verify::loadSuite("no-such-suite"); }}) {
    try {
      load();
      BOOST_FAIL("loaded a suite that does not exist");
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      BOOST_TEST(what.find("no-such-suite") != std::string::npos, what);
      BOOST_TEST(what.find("ci, full, realistic") != std::string::npos, what);
    }
  }
}

BOOST_AUTO_TEST_CASE(absurd_values_are_refused) {
  const std::vector<Case> cases{
      {"rate 1e9 Hz", [](Json& j) { j["run"]["rate_hz"] = 1e9; },
       "/run/rate_hz: found 1000000000.0, expected a number in [1, 1e+06] (Hz)"},
      {"a sweep rate of 0.5 Hz", [](Json& j) { j["sweep"] = {{{"rate_hz", 0.5}}}; },
       "/sweep/0/rate_hz: found 0.5, expected a number in [1, 1e+06] (Hz)"},
      {"a study rate of 1e12 Hz", [](Json& j) { j["convergence"]["rates"][1] = 1e12; },
       "/convergence/rates/1: found 1000000000000.0, expected a number in [1, 1e+06] (Hz)"},
      {"duration 1e9 s", [](Json& j) { j["run"]["duration"] = 1e9; },
       "/run/duration: found 1000000000.0, expected a number in [0.001, 10000] (s)"},
      {"duration 1e-300 s", [](Json& j) { j["run"]["duration"] = 1e-300; },
       "/run/duration: found 1e-300, expected a number in [0.001, 10000] (s)"},
      {"a law twice", [](Json& j) { j["laws"] = {"eq22", "eq25", "eq22"}; },
       "/laws/2: found \"eq22\", expected each law once (its trials would count twice)"},
      {"a study duration of 1e9 s", [](Json& j) { j["convergence"]["duration"] = 1e9; },
       "/convergence/duration: found 1000000000.0, expected a number in [0.001, 10000] (s)"},
      {"1e8 output samples",
       [](Json& j) {
         j["run"]["duration"] = 1000.0;
         j["run"]["output_interval"] = 1e-5;
       },
       "/run/output_interval: found 1e-05, expected an output interval >= 0.0001 s "
       "(/run/duration / 1e7: at most 1e7 output samples per run)"},
      {"max_steps 1e30", [](Json& j) { j["run"]["max_steps"] = 1e30; },
       "/run/max_steps: found 1e+30, expected a whole number in [1, 1e+12]"},
      {"max_steps 2.5", [](Json& j) { j["run"]["max_steps"] = 2.5; },
       "/run/max_steps: found 2.5, expected a whole number in [1, 1e+12]"},
      {"max_wall_seconds 1e9", [](Json& j) { j["run"]["max_wall_seconds"] = 1e9; },
       "/run/max_wall_seconds: found 1000000000.0, expected a number in (0, 604800] (s, a week "
       "at most)"},
      {"accuracy 0.9", [](Json& j) { j["run"]["accuracy"] = 0.9; },
       "/run/accuracy: found 0.9, expected " + kAccuracy},
      // walker simulate accepts up to 1e-2 for exploratory runs; a suite gates, and keeps 1e-4.
      {"accuracy 1e-2", [](Json& j) { j["run"]["accuracy"] = 1e-2; },
       "/run/accuracy: found 0.01, expected " + kAccuracy},
      {"a study accuracy of 1e-3", [](Json& j) { j["convergence"]["eps_accuracy"] = 1e-3; },
       "/convergence/eps_accuracy: found 0.001, expected " + kAccuracy},
      {"trials -1", [](Json& j) { j["families"][0]["trials"] = -1; },
       "/families/0/trials: found -1, expected an integer in [0, 100000]"},
      {"trials 1e6", [](Json& j) { j["families"][1]["trials"] = 1000000; },
       "/families/1/trials: found 1000000, expected an integer in [0, 100000]"},
      {"study trials -3", [](Json& j) { j["convergence"]["trials"] = -3; },
       "/convergence/trials: found -3, expected an integer in [0, 100000]"},
      {"a lift of 5 m", [](Json& j) { j["families"][1]["lift"] = {0.0, 5.0}; },
       "/families/1/lift: found [0.0,5.0], expected [min, max] with 0 <= min <= max <= 1 (m)"},
      {"a tilt of 1e308 deg", [](Json& j) { j["families"][0]["tilt_deg"] = 1e308; },
       "/families/0/tilt_deg: found 1e+308, expected a number in [0, 90] (deg)"},
      {"eps 1e308", [](Json& j) { j["run"]["eps"] = 1e308; },
       "/run/eps: found 1e+308, expected a number in (0, 1000] (rad/s)"},
      {"torque_scale 0", [](Json& j) { j["sweep"] = {{{"torque_scale", 0}}}; },
       "/sweep/0/torque_scale: found 0.0, expected a number in (0, 100] (times the "
       "morphology's torque limits)"},
      {"fixed steps in a suite", [](Json& j) { j["run"]["integrator"] = "rk-merson-fixed"; },
       "/run/integrator: found \"rk-merson-fixed\", expected an error-controlled integrator "
       "(cpodes, rk-merson or rk3): a suite's checks gate, and a fixed-step integrator's error "
       "has no bound"},
      {"a fixed-step study integrator",
       [](Json& j) { j["convergence"]["rate_integrator"] = "semi-explicit-euler2"; },
       "/convergence/rate_integrator: found \"semi-explicit-euler2\", expected an "
       "error-controlled integrator (cpodes, rk-merson or rk3): a suite's checks gate, and a "
       "fixed-step integrator's error has no bound"},
      {"first-order Euler in a suite", [](Json& j) { j["run"]["integrator"] = "semi-explicit-euler"; },
       "/run/integrator: found \"semi-explicit-euler\", expected an error-controlled integrator "
       "(cpodes, rk-merson or rk3): a suite's checks gate, and a fixed-step integrator's error "
       "has no bound"},
      {"a comma in a family name", [](Json& j) { j["families"][2]["name"] = "t,ip"; },
       "/families/2/name: found \"t,ip\", expected a name of 1 to 64 characters from A-Z a-z "
       "0-9 _ . - starting with a letter or a digit"},
      {"two families of one name", [](Json& j) { j["families"][2]["name"] = "stance"; },
       "/families/2/name: found \"stance\", expected a unique family name"},
      {"a quote in the suite name", [](Json& j) { j["name"] = "ci'"; },
       "/name: found \"ci'\", expected a name of 1 to 64 characters from A-Z a-z 0-9 _ . - "
       "starting with a letter or a digit"},
      {"a plan of 1.8e6 jobs",
       [](Json& j) {
         for (int f : {0, 1}) {
           j["families"][f]["trials"] = 100000;
           j["families"][f].erase("laws");  // every law of the suite in both
         }
       },
       "<document>: found <a plan of 1.80021e+06 jobs>, expected a suite of at most 1e6 jobs "
       "(configurations x laws x trials, the convergence studies, the experiments and the "
       "maps)"},
  };
  for (const Case& c : cases) checkSingleProblem(c);
}

BOOST_AUTO_TEST_CASE(deep_nesting_and_bad_files_are_refused) {
  BOOST_TEST(errorOf(std::string(100000, '[') + std::string(100000, ']')) ==
             "bad.json: 1 problem(s) in the suite file:\n  <document>: found <arrays and objects "
             "nested 100000 levels deep (level 65 opens at byte 65)>, expected JSON nested at "
             "most 64 levels deep");
  const fs::path fifo = fs::temp_directory_path() / ("walker_test_suite_fifo_" + std::to_string(::getpid()));
  fs::remove(fifo);
  BOOST_REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  for (const std::string& path :
       {fifo.string(), std::string("/dev/zero"), std::string(WALKER_SOURCE_DIR),
        std::string("/nonexistent.json")}) {
    BOOST_TEST_CONTEXT(path) {
      try {
        verify::loadSuite(path);
        BOOST_FAIL("loaded " << path);
      } catch (const std::invalid_argument& e) {
        const std::string msg = e.what();
        BOOST_TEST(msg.rfind(path + ": 1 problem(s) in the suite file:\n  <document>: found "
                                    "<cannot read the file: ", 0) == 0, msg);
        BOOST_TEST(msg.find(">, expected a compiled-in suite (ci, full, realistic) or a readable "
                            "suite JSON file") != std::string::npos, msg);
      }
    }
  }
  fs::remove(fifo);
}

// Seeds (docs/theory.md section 5.5): SplitMix64's reference outputs, the stream of a
// family and study, and a plan whose seeds are distinct across trials, families, studies
// and experiments and equal across laws.
BOOST_AUTO_TEST_CASE(seeds_are_splitmix64s_and_distinct_where_they_must_be) {
  // Vigna's splitmix64.c from seed 1234567 (recomputed independently in Python).
  verify::SplitMix64 g(1234567);
  for (std::uint64_t want : {6457827717110365317ull, 3203168211198807973ull, 9817491932198370423ull,
                             4593380528125082431ull, 16408922859458223821ull})
    BOOST_TEST(g.next() == want);
  verify::SplitMix64 h(1234567);
  for (std::uint64_t k = 0; k < 4; ++k) BOOST_TEST(verify::trialSeed(1234567, k) == h.next());
  // The stream of the main trials of family "stance" under master seed 1: SplitMix64(1 XOR
  // FNV-1a-64("main/stance")).next(), computed independently in Python.
  BOOST_TEST(verify::streamSeed(1, "main/stance") == 10527231410021818ull);
  const verify::Suite s = verify::loadSuite("ci");
  const std::vector<verify::Job> jobs = verify::planJobs(s);
  BOOST_TEST(static_cast<double>(jobs.size()) == verify::plannedJobCount(s));
  std::map<std::uint64_t, std::string> first;
  std::map<std::string, std::uint64_t> by_trial;
  for (const verify::Job& j : jobs) {
    const std::string experiment = j.experiment >= 0 ? s.experiments[j.experiment].name : "";
    const std::string where = std::string(verify::toString(j.study)) + "/" + experiment + "/" +
                              j.family + "/" + std::to_string(j.trial);
    const auto [it, fresh] = by_trial.emplace(where, j.seed);
    // Equal across laws (and across configurations of the main trials)...
    BOOST_TEST(it->second == j.seed, where);
    if (!fresh) continue;
    // ...and distinct across everything else.
    const auto [other, unseen] = first.emplace(j.seed, where);
    BOOST_TEST(unseen, "seed " << j.seed << " of " << where << " is also " << other->second);
  }
  BOOST_TEST(by_trial.size() > 50u);
}

BOOST_AUTO_TEST_CASE(experiments_and_maps_are_read_and_refused_where_wrong) {
  const verify::Suite s = verify::loadSuite("ci");
  BOOST_TEST_REQUIRE(!s.experiments.empty());
  BOOST_TEST_REQUIRE(!s.maps.empty());
  std::size_t controls = 0;
  for (const auto& e : s.experiments) {
    controls += e.expect != verify::Expectation::none;
    BOOST_TEST(!e.isolates.empty(), e.name);
    BOOST_TEST(!e.if_holds.empty(), e.name);
    BOOST_TEST(!e.if_fails.empty(), e.name);
  }
  BOOST_TEST(controls >= 4u);  // positive and negative, passivity and GAS
  const std::vector<Case> cases = {
      {"a variant expected to hold",
       [](Json& j) { j["experiments"][2]["expect"] = "holds"; },
       "/experiments/2/expect: found \"holds\", expected fails or none with a variant (a law "
       "made wrong on purpose)"},
      {"an experiment on a family that does not exist",
       [](Json& j) { j["experiments"][0]["family"] = "nowhere"; },
       "/experiments/0/family: found \"nowhere\", expected the name of one of the suite's "
       "families"},
      {"a bound on a finding that is not a held literal claim",
       [](Json& j) { j["experiments"][2]["deficit_at_most"] = 0.1; },
       "/experiments/2/deficit_at_most: found 0.1, expected no bound unless expect is holds and "
       "claim literal"},
      {"a map grid of 60 points a side",
       [](Json& j) { j["maps"][0]["kp"] = {0.5, 20, 60}; },
       "/maps/0/kp: found [0.5,20,60], expected [lo, hi, n] with 0 < lo <= hi <= 10000 and n in "
       "1..50"},
      {"an equilibrium start with a tilt",
       [](Json& j) { j["families"][0]["tilt_deg"] = 3; },
       "/families/0/start: found \"equilibrium\", expected tilt_deg 0 and lift [0, 0] with an "
       "equilibrium start (the base is re-seated on its feet)"},
  };
  for (const Case& c : cases) checkSingleProblem(c);
  Json j = ciDocument();
  j["experiments"][0]["run"]["gains"] = 1;
  const std::string e = errorOf(j.dump());
  BOOST_TEST(e.find("/experiments/0/run/gains: found 1, expected no such key") != std::string::npos, e);
}

// Duplicate keys: a second "trials" would silently win in a suite, a second value in a
// trial row (even one whose checksum matches its text).
BOOST_AUTO_TEST_CASE(duplicate_keys_are_refused) {
  std::string text = verify::loadSuiteText("ci");
  const std::size_t at = text.find("\"trials\":");
  BOOST_TEST_REQUIRE(at != std::string::npos);
  text.insert(at, "\"trials\": 100000, ");
  const std::string msg = errorOf(text);
  BOOST_TEST(msg.find("duplicate key \"trials\"") != std::string::npos, msg);
  const std::string row = R"({"job":1,"law":"pd","job":2)";
  const std::string line = row + ",\"checksum\":\"" + verify::checksum(row + "}") + "\"}";
  try {
    verify::parseRow(line, "rows:1");
    BOOST_FAIL("accepted a row with a duplicate key");
  } catch (const verify::RowError& e) {
    const std::string what = e.what();
    BOOST_TEST(what.find("rows:1: /job: found <a second \"job\">") == 0u, what);
  }
}

// The trial-row fuzzer's seeds (fuzz/seeds/rows) are rows the reader accepts once signed
// the way the harness signs them (the text up to its last '}'), so that the fuzzer starts
// behind the checksum and the schema; number-overflow.json is refused on purpose.
BOOST_AUTO_TEST_CASE(the_row_fuzzers_seeds_are_rows_the_reader_accepts) {
  const std::filesystem::path dir = std::filesystem::path(WALKER_SOURCE_DIR) / "fuzz/seeds/rows";
  int seeds = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::ifstream in(entry.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string body = text.substr(0, text.rfind('}'));
    const std::string line = body + ",\"checksum\":\"" + verify::checksum(body + "}") + "\"}";
    BOOST_TEST_CONTEXT(entry.path().filename().string()) {
      if (entry.path().filename() == "number-overflow.json") {
        BOOST_CHECK_THROW(verify::parseRow(line, "seed:1"), verify::RowError);
        continue;
      }
      ++seeds;
      try {
        verify::parseRow(line, "seed:1");
      } catch (const verify::RowError& e) {
        BOOST_ERROR(e.what());
      }
    }
  }
  BOOST_TEST(seeds >= 7);
}

BOOST_AUTO_TEST_CASE(a_law_selector_is_the_laws_it_names_from_the_table) {
  // ci names its laws by selector; the same suite with every selector replaced by the laws
  // the table gives it (the paper's laws of that claim kind, in the list's order) plans the
  // same jobs, seeds and all.
  using Kind = control::Claim::Kind;
  auto named = [](const std::string& selector) {
    Json ids = Json::array();
    for (control::LawId id : control::paperLaws()) {
      const Kind k = control::lawInfo(id).claim.kind;
      if (selector == "paper:all" || (selector == "paper:passivity" && k == Kind::passivity) ||
          (selector == "paper:lyapunov" && k == Kind::lyapunov))
        ids.push_back(control::toString(id));
    }
    return ids;
  };
  int selectors = 0;
  std::function<void(Json&)> expand = [&](Json& j) {
    if (j.is_object()) {
      for (auto& [key, value] : j.items()) {
        if (key == "laws" && value.is_array() && value.size() == 1 && value[0].is_string() &&
            value[0].get<std::string>().rfind("paper:", 0) == 0) {
          value = named(value[0].get<std::string>());
          ++selectors;
        } else {
          expand(value);
        }
      }
    } else if (j.is_array()) {
      for (Json& x : j) expand(x);
    }
  };
  Json explicit_ci = ciDocument();
  expand(explicit_ci);
  BOOST_TEST(selectors >= 3);  // the suite's, the stance families', the convergence study's
  const std::vector<verify::Job> a = verify::planJobs(verify::parseSuite(ciDocument().dump(), "ci"));
  const std::vector<verify::Job> b = verify::planJobs(verify::parseSuite(explicit_ci.dump(), "x"));
  BOOST_TEST_REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    BOOST_TEST((a[i].law == b[i].law), i);
    BOOST_TEST(a[i].family == b[i].family, i);
    BOOST_TEST(a[i].seed == b[i].seed, i);
  }
  // The kinds split the paper's laws as the ci suite's families always have.
  BOOST_TEST(named("paper:passivity").dump() == R"(["eq2","eq12","eq22","eq25"])");
  BOOST_TEST(named("paper:lyapunov").dump() == R"(["eq8","eq10","eq15","eq27","eq36"])");
  BOOST_TEST(named("paper:all").size() == control::kPaperLawCount);
}
