// Tests of verification/runner/messages.cpp: StderrCapture takes standard error over, hands each
// CPodes message block (as Simbody's CPodes prints it: a blank line, "[CPODES ...]", its
// text, a blank line) to its callback once with the simulated time it names, passes every
// other line through in order, echoes everything with `echo`, and gives file descriptor 2
// back when it ends.  Standard error itself is pointed at a file for each test, so that
// what was passed through can be read back.
#include <boost/test/unit_test.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <walker/verification/runner/messages.hpp>

namespace fs = std::filesystem;
using walker::verify::StderrCapture;

namespace {

/// Points file descriptor 2 at a fresh file for its lifetime; text() is what reached it.
class StderrToFile {
 public:
  StderrToFile()
      : path_(fs::temp_directory_path() /
              ("walker_test_messages_" + std::to_string(::getpid()) + "_" + std::to_string(++count_))) {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    BOOST_TEST_REQUIRE(fd >= 0);
    BOOST_TEST_REQUIRE(::dup2(fd, 2) == 2);
    ::close(fd);
  }
  ~StderrToFile() {
    std::fflush(stderr);
    ::dup2(saved_, 2);
    ::close(saved_);
    fs::remove(path_);
  }
  std::string text() const {
    std::fflush(stderr);
    std::ifstream in(path_, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

 private:
  static inline int count_ = 0;
  fs::path path_;
  int saved_ = -1;
};

struct Message {
  double time;
  std::string text;
};

/// The messages a capture reported, gathered on its reader thread.
struct Collected {
  std::mutex mutex;
  std::vector<Message> all;
  std::function<void(double, const std::string&)> callback() {
    return [this](double t, const std::string& text) {
      std::lock_guard<std::mutex> lock(mutex);
      all.push_back({t, text});
    };
  }
};

/// What CPodes prints for a step-limit failure at time t (its cpProcessError: a newline,
/// the header line, the text, two newlines).
std::string cpodesBlock(const std::string& t) {
  return "\n[CPODES ERROR]  CPode\n  At t = " + t + ", mxstep steps taken before reaching tout.\n\n";
}

void print(const std::string& s) {
  std::fputs(s.c_str(), stderr);
  std::fflush(stderr);
}

}  // namespace

BOOST_AUTO_TEST_CASE(blocks_are_reported_with_their_time_and_other_lines_pass_through) {
  StderrToFile file;
  Collected got;
  {
    StderrCapture capture(false, got.callback());
    BOOST_TEST_REQUIRE(capture.active());
    print("before\n");
    print(cpodesBlock("0.0899924"));
    print("between: the [CPODES text inside a line is no block\n");
    print(cpodesBlock("1.5"));
    print("after\n");
  }
  // Ended: standard error is the file again, not the pipe.
  print("restored\n");
  BOOST_TEST(file.text() == "before\nbetween: the [CPODES text inside a line is no block\nafter\nrestored\n");
  BOOST_TEST_REQUIRE(got.all.size() == 2u);
  BOOST_TEST(got.all[0].time == 0.0899924);
  BOOST_TEST(got.all[1].time == 1.5);
  BOOST_TEST(got.all[0].text ==
             "[CPODES ERROR]  CPode\n  At t = 0.0899924, mxstep steps taken before reaching tout.\n\n");
}

BOOST_AUTO_TEST_CASE(echo_passes_the_blocks_through_too) {
  StderrToFile file;
  Collected got;
  {
    StderrCapture capture(true, got.callback());
    print("line\n");
    print(cpodesBlock("2"));
  }
  BOOST_TEST(file.text() == "line\n\n[CPODES ERROR]  CPode\n  At t = 2, mxstep steps taken before reaching tout.\n\n");
  BOOST_TEST_REQUIRE(got.all.size() == 1u);
  BOOST_TEST(got.all[0].time == 2.0);
}

// A block that names no time is reported with NaN; a block cut off by the end of the
// capture (no closing blank line) and a last line without its newline are not lost.
BOOST_AUTO_TEST_CASE(timeless_and_unfinished_blocks_and_unterminated_lines) {
  StderrToFile file;
  Collected got;
  {
    StderrCapture capture(false, got.callback());
    print("\n[CPODES WARNING]  CPodeSetX\n  something without a time\n\n");
    print("no newline at the end");
  }
  {
    StderrCapture capture(false, got.callback());
    print("\n[CPODES ERROR]  CPode\n  At t = 3.25, cut off");
  }
  BOOST_TEST(file.text() == "no newline at the end\n");
  BOOST_TEST_REQUIRE(got.all.size() == 2u);
  BOOST_TEST(std::isnan(got.all[0].time));
  BOOST_TEST(got.all[1].time == 3.25);
  BOOST_TEST(got.all[1].text == "[CPODES ERROR]  CPode\n  At t = 3.25, cut off\n");
}

// write() reaches the real standard error at once, past the capture (the progress line);
// a message printed by another thread (the integrating one) is reported like any other.
BOOST_AUTO_TEST_CASE(write_bypasses_the_capture_and_other_threads_are_captured) {
  StderrToFile file;
  Collected got;
  {
    StderrCapture capture(false, got.callback());
    capture.write("progress\n");
    BOOST_TEST(file.text() == "progress\n");  // already there, before the capture ends
    std::thread worker([] { print(cpodesBlock("0.5")); });
    worker.join();
  }
  BOOST_TEST(file.text() == "progress\n");
  BOOST_TEST_REQUIRE(got.all.size() == 1u);
  BOOST_TEST(got.all[0].time == 0.5);
}
