// Tests of apps/plot.cpp: the time window, the figures skipped for a run without a PSS, and
// Fig. 9's bound drawn without squashing the signal.  gnuplot is replaced by a command that
// does not exist, so the tests read the .dat and .gp files (the PNGs are not drawn).
#include <boost/test/unit_test.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <walker/apps/plot.hpp>
#include <walker/controller/laws.hpp>
#include <walker/verification/simulation/csv_schema.hpp>

using namespace walker;
namespace fs = std::filesystem;
namespace csv = walker::sim::csv;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const char* kJoints[3] = {"hip_yaw", "hip_pitch", "knee"};

/// A CSV with the columns the figures need, two legs on the right (RR, FR) and two on the
/// left, t = 0, 0.1, ..., 1.  `pss`: a PSS torque of 0.2 N m per joint and σ nonzero;
/// otherwise everything a pd run has (zeros).  `law36`: (36)'s outputs are columns too, as
/// the writer writes them for a run of (36): f_v nonzero where σ is, κ falling with a PSS.
fs::path writeCsv(const fs::path& dir, bool pss, bool law36) {
  namespace out36 = control::law36_output;
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<std::string> cols = {csv::t.name()};
  for (const char* leg : {"RR", "FR", "FL", "RL"}) {
    cols.push_back(csv::F_z.name(leg));
    for (const char* j : kJoints)
      for (const csv::Column* c : {&csv::q, &csv::qdes, &csv::qd, &csv::tau, &csv::taupss})
        cols.push_back(c->name(std::string(leg) + "_" + j));
  }
  for (const csv::Column* c : {&csv::com_vx, &csv::com_vy, &csv::com_vz, &csv::sigma})
    cols.push_back(c->name());
  if (law36)
    for (const char* c : {out36::kappa, out36::f_v, out36::p_s}) cols.push_back(c);
  const fs::path csv = dir / "run.csv";
  std::ofstream out(csv);
  for (size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i];
  out << "\n";
  for (int r = 0; r <= 10; ++r) {
    const double t = 0.1 * r;
    for (size_t i = 0; i < cols.size(); ++i) {
      const std::string& c = cols[i];
      double v = 0.01 * r;
      if (c == csv::t.name()) v = t;
      else if (csv::taupss.match(c)) v = pss ? 0.2 : 0;
      else if (c == csv::sigma.name() || c == out36::f_v) v = pss ? 0.5 - 0.1 * r : 0;
      else if (c == out36::p_s) v = 0;
      else if (c == out36::kappa) v = pss ? 1 - 0.05 * r : 1;
      out << (i ? "," : "") << v;
    }
    out << "\n";
  }
  return csv;
}

/// A directory under the temp dir, named by the process too: other worktrees may run the
/// same test at the same time.
fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("walker_test_plot_" + name + "_" + std::to_string(getpid()));
}

apps::PlotOptions noGnuplot() {
  apps::PlotOptions o;
  o.gnuplot = "walker-test-no-such-gnuplot";
  return o;
}

}  // namespace

BOOST_AUTO_TEST_CASE(window_syntax) {
  const auto w = apps::parseWindow("5:7.5");
  BOOST_TEST(w.first == 5.0);
  BOOST_TEST(w.second == 7.5);
  for (const char* bad : {"5", "7:5", "a:b", "5:", "1:2x", "3:3"})
    BOOST_CHECK_THROW(apps::parseWindow(bad), std::invalid_argument);
}

BOOST_AUTO_TEST_CASE(window_cuts_every_figure) {
  const fs::path dir = scratch("window");
  const fs::path csv = writeCsv(dir, true, true);
  apps::PlotOptions o = noGnuplot();
  o.window = apps::parseWindow("0.25:0.55");
  std::ostringstream log;
  BOOST_TEST(apps::plotRun(csv.string(), (dir / "figs").string(), log, o) == 1);  // no gnuplot
  // Rows t = 0.3, 0.4, 0.5: three data lines after the two comment lines.
  const std::string dat = slurp(dir / "figs" / "fig03_tracking_rear_right.dat");
  BOOST_TEST(std::count(dat.begin(), dat.end(), '\n') == 5);
  BOOST_TEST(dat.find("\n0.3 ") != std::string::npos);
  BOOST_TEST(dat.find("\n0.6 ") == std::string::npos);
  // A window with no row: exit status 2, named.
  o.window = apps::parseWindow("5:7");
  log.str("");
  BOOST_TEST(apps::plotRun(csv.string(), (dir / "figs2").string(), log, o) == 2);
  BOOST_TEST(log.str().find("no row has t in the window [5, 7]") != std::string::npos, log.str());
}

// A run of law pd: Figs. 9-11 would be empty; they are skipped, and the log says why.
BOOST_AUTO_TEST_CASE(run_without_pss_skips_its_figures) {
  const fs::path dir = scratch("pd");
  const fs::path csv = writeCsv(dir, false, false);
  std::ostringstream log;
  apps::plotRun(csv.string(), (dir / "figs").string(), log, noGnuplot());
  for (const char* f : {"fig09_pss_torque_right", "fig10_fv_minus_ps", "fig11_kappa"}) {
    BOOST_TEST(!fs::exists(dir / "figs" / (std::string(f) + ".gp")), f);
    BOOST_TEST(log.str().find(std::string("skipped ") + f + ": ") != std::string::npos, log.str());
  }
  BOOST_TEST(fs::exists(dir / "figs" / "fig08_torques_right.gp"));
  // With a PSS they are drawn, and nothing is skipped.
  const fs::path dir2 = scratch("pss");
  log.str("");
  apps::plotRun(writeCsv(dir2, true, true).string(), (dir2 / "figs").string(), log, noGnuplot());
  BOOST_TEST(log.str().find("skipped") == std::string::npos, log.str());
  BOOST_TEST(fs::exists(dir2 / "figs" / "fig11_kappa.gp"));
}

// A run of a PSS law other than (36) has no kappa, f_v or p_s column (they are (36)'s
// outputs): Fig. 10 is σ alone, Fig. 11 is skipped for want of the column, and nothing
// asks for the missing columns.
BOOST_AUTO_TEST_CASE(run_of_another_pss_law_has_fig10_without_fig11) {
  const fs::path dir = scratch("eq22");
  std::ostringstream log;
  apps::plotRun(writeCsv(dir, true, false).string(), (dir / "figs").string(), log, noGnuplot());
  BOOST_TEST(log.str().find("missing column") == std::string::npos, log.str());
  BOOST_TEST(fs::exists(dir / "figs" / "fig09_pss_torque_right.gp"));
  const std::string gp = slurp(dir / "figs" / "fig10_fv_minus_ps.gp");
  BOOST_TEST(gp.find("title 'sigma'") != std::string::npos, gp);
  BOOST_TEST(gp.find("title 'f_v'") == std::string::npos, gp);
  BOOST_TEST(gp.find("the law is not (36)") != std::string::npos, gp);
  BOOST_TEST(!fs::exists(dir / "figs" / "fig11_kappa.gp"));
  BOOST_TEST(log.str().find("skipped fig11_kappa: no kappa column") != std::string::npos, log.str());
}

// Fig. 9: the y range is the data's; a bound far outside it is a note, not a line that
// squashes the signal.  Fig. 10: f_v - p_s, f_v and p_s in three panels.
BOOST_AUTO_TEST_CASE(fig09_bound_and_fig10_panels) {
  const fs::path dir = scratch("fig09");
  const fs::path csv = writeCsv(dir, true, true);
  apps::PlotOptions o = noGnuplot();
  o.pss_budget = 1.5;  // bound 4.5 N m; the sums are 0.6 N m
  std::ostringstream log;
  apps::plotRun(csv.string(), (dir / "figs").string(), log, o);
  const std::string gp = slurp(dir / "figs" / "fig09_pss_torque_right.gp");
  BOOST_TEST(gp.find("set yrange [") != std::string::npos, gp);
  BOOST_TEST(gp.find("'= 4.5 N m'") != std::string::npos, gp);
  BOOST_TEST(gp.find("'(outside this range)'") != std::string::npos, gp);
  BOOST_TEST(gp.find("4.5 with lines") == std::string::npos, gp);
  BOOST_TEST(gp.find("set key at screen 0.76") != std::string::npos);  // right of the frame
  // A bound inside the range is drawn as lines too.
  o.pss_budget = 0.2;  // bound 0.6 N m = the sums
  apps::plotRun(csv.string(), (dir / "figs").string(), log, o);
  const std::string gp2 = slurp(dir / "figs" / "fig09_pss_torque_right.gp");
  BOOST_TEST(gp2.find("0.6 with lines") != std::string::npos, gp2);
  const std::string gp10 = slurp(dir / "figs" / "fig10_fv_minus_ps.gp");
  BOOST_TEST(gp10.find("multiplot layout 3,1") != std::string::npos, gp10);
}
