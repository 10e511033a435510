// OUT/plots/ (report.hpp, writePlots): per law with a convergence study, <law>.dat (the
// literal deficit, |Π| and |W_rot| against ε or the control rate, a block per study) and
// <law>.gp (a log-log panel per study), and the PNG gnuplot makes of them
// (io/gnuplot.hpp: no shell, every text quoted).
#include <walker/verification/report/report.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <walker/io/gnuplot.hpp>
#include <walker/io/process.hpp>
#include <walker/verification/report/report_internal.hpp>

namespace walker::report {

using detail::jsonNumber;
using detail::writeFile;

// =========================================================================================
// Plots

namespace {

/// Text quoted for a gnuplot script (io/gnuplot.hpp).
constexpr auto& gpString = io::gnuplotString;

/// Law ids as file names.
std::string fileStem(const std::string& law) {
  std::string s;
  for (char c : law)
    s += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  return s.empty() ? "law" : s;
}
/// A positive value for a log axis, else gnuplot's missing marker.
std::string logValue(const Json& v) {
  const double x = std::fabs(jsonNumber(v));
  if (!(x > 0) || !std::isfinite(x)) return "?";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

struct Panel {
  std::string title, xlabel;
  std::vector<int> columns;  ///< data columns (2..4) with some positive value
};

/// One study as a .dat block (x, deficit, |Π|, |W_rot|) and its panel.
Panel studyBlock(const Json& study, std::ostringstream& dat) {
  Panel p;
  const bool eps = study["study"] == "eps";
  p.title = std::string(eps ? "\xCE\xB5 study" : "control-rate study") + " (" +
            study["mode"].get<std::string>() + ", " + study["pss"].get<std::string>() + ", " +
            study["family"].get<std::string>() + ")";
  p.xlabel = eps ? "\xCE\xB5 [rad/s]" : "control rate [Hz]";
  const char* setting = eps ? "eps" : "rate_hz";
  const char* keys[] = {"mean_literal_deficit", "mean_Pi", "mean_W_rot"};
  dat << "# " << study["study"].get<std::string>() << " " << study["mode"].get<std::string>() << " "
      << study["pss"].get<std::string>() << " " << study["family"].get<std::string>()
      << "\n# x deficit |Pi| |W_rot|\n";
  bool has[3] = {false, false, false};
  for (const auto& pt : study["points"]) {
    dat << logValue(pt[setting]);
    for (int k = 0; k < 3; ++k) {
      const std::string v = logValue(pt[keys[k]]);
      has[k] = has[k] || (v != "?" && logValue(pt[setting]) != "?");
      dat << " " << v;
    }
    dat << "\n";
  }
  dat << "\n\n";
  for (int k = 0; k < 3; ++k)
    if (has[k]) p.columns.push_back(k + 2);
  return p;
}

/// The gnuplot script for one law's panels.
std::string gnuplotScript(const std::string& law, const std::string& stem,
                          const std::vector<Panel>& panels) {
  static const char* titles[] = {"", "", "literal deficit", "|\xCE\xA0|", "|W_{rot}|"};
  // Distinct dashes and points, so that coinciding curves stay visible.
  static const char* styles[] = {"", "", "lw 2 pt 7 lc rgb 'black'", "dt 2 pt 5 lc rgb '#1f77b4'",
                                 "dt 3 pt 9 lc rgb '#d62728'"};
  std::ostringstream gp;
  gp << "set terminal pngcairo enhanced size 900," << 60 + 320 * panels.size() << " font ',10'\n"
     << "set encoding utf8\nset output " << gpString(stem + ".png")
     << "\nset datafile missing '?'\n"
     << "set logscale xy\nset grid\nset key outside right top\nset ylabel 'energy [J]'\n"
     << "set format y '10^{%L}'\n"
     << "set multiplot layout " << panels.size() << ",1 title "
     << gpString(law + ": literal deficit and ledger terms (means over trials)") << "\n";
  for (std::size_t i = 0; i < panels.size(); ++i) {
    gp << "set title " << gpString(panels[i].title) << "\nset xlabel "
       << gpString(panels[i].xlabel) << "\nplot ";
    for (std::size_t c = 0; c < panels[i].columns.size(); ++c) {
      const int col = panels[i].columns[c];
      gp << (c ? ", " : "") << gpString(stem + ".dat") << " index " << i << " using 1:" << col
         << " with linespoints " << styles[col] << " title " << gpString(titles[col]);
    }
    gp << "\n";
  }
  gp << "unset multiplot\n";
  return gp.str();
}

/// A stability map: the dominant Re λ over K_P x K_D (log axes, a diverging palette), the
/// stable points circled, and the gains at which the suite's trials observed GAS (a filled
/// dot when every trial there converged, a cross otherwise).
std::string mapScript(const std::string& law, const std::string& stem, double span) {
  std::ostringstream gp;
  gp << "set terminal pngcairo size 800,600\nset output " << gpString(stem + ".png") << "\n"
     << "set logscale xy\nset xlabel 'K_P [N m/rad]'\nset ylabel 'K_D [N m s/rad]'\n"
     << "set title " << gpString(law + ": largest non-neutral Re of the linearized closed "
                                      "loop's eigenvalues [1/s]")
     << "\nset cbrange [" << -span << ":" << span << "]\n"
     << "set palette defined (0 'blue', 0.5 'white', 1 'red')\n"
     << "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\nset key outside bottom center\n"
     << "plot " << gpString(stem + ".dat") << " index 0 using 1:2:3 with points pt 5 ps 5 palette notitle, \\\n"
     << "     '' index 0 using 1:($3 < 0 ? $2 : 1/0) with points pt 6 ps 5 lc 'black' title "
        "'linearly stable', \\\n"
     << "     '' index 1 using 1:($3 > 0 ? $2 : 1/0) with points pt 7 ps 1.5 lc 'black' title "
        "'GAS observed in every trial', \\\n"
     << "     '' index 1 using 1:($3 > 0 ? 1/0 : $2) with points pt 2 ps 2 lc 'black' title "
        "'GAS not observed'\n";
  return gp.str();
}

/// OUT/plots/map_<law>.dat, .gp and .png for each stability map of the summary.
void writeMaps(const Json& summary, const fs::path& plots, const ReportOptions& options,
               PlotOutcome& outcome) {
  for (const Json& m : summary.value("maps", Json::array())) {
    const std::string law = m["law"].get<std::string>();
    std::ostringstream dat;
    double span = 0;
    for (const Json& p : m["points"])
      if (p["equilibrium"].get<bool>() && p["growth"].is_number()) {
        dat << jsonNumber(p["kp"]) << " " << jsonNumber(p["kd"]) << " " << jsonNumber(p["growth"]) << "\n";
        span = std::max(span, std::abs(jsonNumber(p["growth"])));
      }
    dat << "\n\n";
    for (const Json& o : m["observed"])
      dat << jsonNumber(o["kp"]) << " " << jsonNumber(o["kd"]) << " "
          << (o["converged"] == o["run"] ? 1 : 0) << "\n";
    if (!(span > 0)) span = 1;
    const std::string stem = "map_" + fileStem(law);
    writeFile(plots / (stem + ".dat"), dat.str());
    writeFile(plots / (stem + ".gp"), mapScript(law, stem, span));
    if (!outcome.gnuplot_found) continue;
    const std::string problem = io::runGnuplot(options.gnuplot, plots, stem, "plots");
    if (problem.empty())
      outcome.png_by_law["map:" + law] = "plots/" + stem + ".png";
    else
      outcome.problems.push_back(problem);
  }
}

}  // namespace

PlotOutcome writePlots(const Json& summary, const fs::path& out_dir, const ReportOptions& options) {
  PlotOutcome outcome;
  outcome.requested = options.plots;
  const bool maps = !summary.value("maps", Json::array()).empty();
  if (!options.plots || (summary["studies"].empty() && !maps)) return outcome;
  const fs::path plots = out_dir / "plots";
  fs::create_directories(plots);
  outcome.gnuplot_found = !io::findProgram(options.gnuplot).empty();
  if (!outcome.gnuplot_found)
    outcome.problems.push_back("gnuplot (`" + options.gnuplot +
                               "`) not found: plots skipped; the .dat and .gp files are in plots/");
  std::vector<std::string> laws;
  for (const auto& s : summary["studies"]) {
    const std::string law = s["law"].get<std::string>();
    if (std::find(laws.begin(), laws.end(), law) == laws.end()) laws.push_back(law);
  }
  for (const auto& law : laws) {
    std::ostringstream dat;
    std::vector<Panel> panels;
    for (const auto& s : summary["studies"]) {
      if (s["law"] != law) continue;
      std::ostringstream block;
      Panel p = studyBlock(s, block);
      if (p.columns.empty()) continue;  // nothing positive to put on a log scale
      dat << block.str();
      panels.push_back(p);
    }
    if (panels.empty()) {
      outcome.problems.push_back(law + ": nothing to plot on a log scale (every value is zero)");
      continue;
    }
    const std::string stem = fileStem(law);
    writeFile(plots / (stem + ".dat"), dat.str());
    writeFile(plots / (stem + ".gp"), gnuplotScript(law, stem, panels));
    if (!outcome.gnuplot_found) continue;
    const std::string problem = io::runGnuplot(options.gnuplot, plots, stem, "plots");
    if (problem.empty())
      outcome.png_by_law[law] = "plots/" + stem + ".png";
    else
      outcome.problems.push_back(problem);
  }
  writeMaps(summary, plots, options, outcome);
  return outcome;
}

}  // namespace walker::report
