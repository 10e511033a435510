// Tests of verification/report/junit.cpp: one test case per trial and check, a <failure> for a
// gating check that failed (with its margin, the seed and the explaining term), a finding
// for a literal claim that does not gate, an <error> for a trial that could not run, and
// the XML escaped.
#include <boost/test/unit_test.hpp>

#include <walker/verification/report/junit.hpp>

using namespace walker;

namespace {

verify::TrialRow row(long job, bool closure_ok) {
  verify::TrialRow r;
  r.job = job;
  r.law = "eq27";
  r.family = "stance";
  r.seed = 18446744073709551615ull;
  r.ok = true;
  verify::CheckResult c;
  c.ran = true;
  c.gating = true;
  c.margin = closure_ok ? 0.5 : -2.0;
  c.pass = closure_ok;
  c.worst = 3e-5;
  c.tol = 1e-5;
  c.t_worst = 0.25;
  r.checks[verify::CheckId::closure] = c;
  verify::CheckResult lit = c;
  lit.gating = false;
  lit.pass = false;
  lit.margin = -100;
  r.checks[verify::CheckId::lyapunov_literal] = lit;
  r.explain.W_rot = 1.5;
  r.explain.Pi_hold = 0.2;
  return r;
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

BOOST_AUTO_TEST_CASE(cases_failures_findings_and_errors) {
  verify::TrialRow bad = row(1, false);
  verify::TrialRow error;
  error.job = 2;
  error.law = "eq8";
  error.family = "drop";
  error.error = "integrator failed: <step> & \"size\"";
  const std::string xml = verify::junitXml({row(0, true), bad, error});
  BOOST_TEST(xml.find("<testsuites tests=\"5\" failures=\"1\" errors=\"1\">") != std::string::npos,
             xml);
  BOOST_TEST(count(xml, "<testcase ") == 5u);
  BOOST_TEST(count(xml, "<failure ") == 1u);
  // The failure names the margin, the seed (all 64 bits) and the case its check.
  BOOST_TEST(xml.find("job 1 trial 0 seed 18446744073709551615: closure\"><failure message=\"margin -2") !=
                 std::string::npos,
             xml);
  // The literal claims are findings: passing cases that carry the explaining term.
  BOOST_TEST(count(xml, "finding (not gating)") == 2u);
  BOOST_TEST(xml.find("explained by W_rot = 1.5 J") != std::string::npos, xml);
  // The error row, escaped.
  BOOST_TEST(xml.find("<error message=\"integrator failed: &lt;step&gt; &amp; &quot;size&quot;\"/>") !=
                 std::string::npos,
             xml);
}
