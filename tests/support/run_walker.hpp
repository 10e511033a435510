// The walker command as the CLI tests run it: build/bin/walker with arguments, in a working
// directory, under a timeout, its output captured; and CHECK_RUN, its exit status and a
// text its output must contain, checked together.  Include after <boost/test/unit_test.hpp>
// (it checks with BOOST_TEST); the test target defines WALKER_BIN_DIR.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <walker/io/process.hpp>

namespace walker::test {

struct Run {
  int status = -1;
  std::string output;  ///< standard output and error
};

/// Runs build/bin/walker with `args` in `dir`; a run that takes more than `timeout` seconds
/// is killed and fails the test, as does a walker killed by a signal.
inline Run runWalkerIn(const std::filesystem::path& dir, const std::vector<std::string>& args,
                       double timeout) {
  std::vector<std::string> argv{std::string(WALKER_BIN_DIR) + "/walker"};
  argv.insert(argv.end(), args.begin(), args.end());
  io::ProgramOptions o;
  o.working_dir = dir;
  o.capture_output = true;
  o.timeout_seconds = timeout;
  const io::ProgramResult r = io::runProgram(argv, o);
  BOOST_TEST_REQUIRE(r.started, r.describe());
  BOOST_TEST(!r.timed_out, "walker hung: killed after " << timeout << " s");
  BOOST_TEST(r.signal == 0, "walker died of signal " << r.signal << ":\n" << r.output);
  return {r.exit_code, r.output};
}

/// Whether the run's output (standard output and error) contains `text`.
inline bool contains(const Run& r, const std::string& text) {
  return r.output.find(text) != std::string::npos;
}

}  // namespace walker::test

/// The run's exit status is `expected_status` and its output contains `text` (each a
/// test failure showing the output).
#define CHECK_RUN(run, expected_status, text)                                              \
  do {                                                                                     \
    const ::walker::test::Run& r_ = (run);                                                 \
    BOOST_TEST(r_.status == (expected_status), r_.output);                                 \
    BOOST_TEST(::walker::test::contains(r_, text),                                         \
               "expected \"" << (text) << "\" in:\n" << r_.output);                        \
  } while (0)
