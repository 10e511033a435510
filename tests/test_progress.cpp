// Tests of apps/progress.cpp: the progress line's text, its estimate of the time left, and
// how often it prints on a terminal and elsewhere.
#include <boost/test/unit_test.hpp>

#include <cstdio>
#include <string>

#include <walker/apps/progress.hpp>

using walker::apps::Progress;

namespace {

std::string contents(std::FILE* f) {
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s += static_cast<char>(c);
  return s;
}

}  // namespace

BOOST_AUTO_TEST_CASE(durations) {
  BOOST_TEST(Progress::duration(0) == "0 s");
  BOOST_TEST(Progress::duration(59.4) == "59 s");
  BOOST_TEST(Progress::duration(185) == "3 min 05 s");
  BOOST_TEST(Progress::duration(3725) == "1 h 02 min");
  BOOST_TEST(Progress::duration(-3) == "0 s");
}

// A quarter done in 30 s: 90 s left at that pace.
BOOST_AUTO_TEST_CASE(line_and_estimate) {
  const std::string l = Progress::line("simulate", 5, 20, " s simulated", 30);
  BOOST_TEST(l == "simulate:  25.0 % (5 of 20 s simulated), 30 s elapsed, about 1 min 30 s left");
  // Nothing done yet, or all done: no estimate.
  BOOST_TEST(Progress::line("x", 0, 20, "", 3).find("left") == std::string::npos);
  BOOST_TEST(Progress::line("x", 20, 20, "", 3).find("left") == std::string::npos);
}

// Not a terminal: plain lines, the first after one interval (a quick job prints none).
BOOST_AUTO_TEST_CASE(not_a_terminal) {
  std::FILE* f = std::tmpfile();
  {
    Progress p("job", 10, "", false, f, 3600);
    for (int i = 0; i < 100; ++i) p.update(0.1 * i);
    p.finish();
  }
  BOOST_TEST(contents(f).empty());
  std::FILE* g = std::tmpfile();
  {
    Progress p("job", 10, "", false, g, 0);  // every update prints
    p.update(1);
    p.update(2);
    p.finish();
  }
  const std::string s = contents(g);
  BOOST_TEST(std::count(s.begin(), s.end(), '\n') == 2, s);
  BOOST_TEST(s.find('\r') == std::string::npos);
  std::fclose(f);
  std::fclose(g);
}

// A terminal: one line rewritten in place, cleared at the end.
BOOST_AUTO_TEST_CASE(terminal) {
  std::FILE* f = std::tmpfile();
  Progress p("job", 10, "", true, f);
  p.update(1);  // within the first 0.2 s: not printed
  BOOST_TEST(contents(f).empty());
  p.finish();
  BOOST_TEST(contents(f).empty());  // nothing printed, nothing to clear
  std::fclose(f);
}
