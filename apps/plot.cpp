#include <walker/apps/plot.hpp>

#include <walker/apps/csv.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <walker/controller/laws.hpp>
#include <walker/core/json_reader.hpp>
#include <walker/io/files.hpp>
#include <walker/io/gnuplot.hpp>
#include <walker/io/process.hpp>
#include <walker/verification/simulation/csv_schema.hpp>

namespace walker::apps {

namespace {

namespace fs = std::filesystem;
namespace csv = sim::csv;

constexpr const char* kLegJoints[3] = {"hip_yaw", "hip_pitch", "knee"};
constexpr const char* kLegJointTitles[3] = {"hip yaw", "hip pitch", "knee"};

/// Text quoted for a gnuplot script (io/gnuplot.hpp).  The texts quoted are built from
/// safe names (readCsv) and fixed words.
constexpr auto& gpString = io::gnuplotString;

std::string num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}


// ---------------------------------------------------------------------------------------
// Figures

struct Series {
  std::string title;
  std::vector<double> y;
  std::string style;  // gnuplot line style options
};

struct Panel {
  Panel(std::string t, std::string y) : title(std::move(t)), ylabel(std::move(y)) {}
  std::string title, ylabel;
  std::vector<Series> series;
  std::vector<std::pair<double, std::string>> hlines;  // constant lines: value, title
  std::string label;        // a note right of the frame, under the key; '\n' breaks lines
  bool yrange_from_data = false;  // y range from the series alone (not the hlines)
};

struct Figure {
  std::string name, title;
  std::vector<Panel> panels;
};

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                          "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string colour(std::size_t i) { return std::string("lc rgb '") + kColours[i % 8] + "'"; }
const std::string kReference = "lw 1 dt 2 lc rgb '#555555'";  // exact values beside seen ones

/// The .dat text: t then every series of every panel, in order.
std::string datText(const Figure& f, const std::vector<double>& t) {
  std::ostringstream d;
  d << "# " << f.title << "\n# t";
  for (const Panel& p : f.panels)
    for (const Series& s : p.series) {
      std::string name = s.title;
      std::replace(name.begin(), name.end(), ' ', '_');
      d << ' ' << name;
    }
  d << '\n';
  for (std::size_t r = 0; r < t.size(); ++r) {
    d << num(t[r]);
    for (const Panel& p : f.panels)
      for (const Series& s : p.series) d << ' ' << (std::isfinite(s.y[r]) ? num(s.y[r]) : "NaN");
    d << '\n';
  }
  return d.str();
}

/// [lo, hi] of the panel's finite series values, padded by 8 % (and widened when flat).
std::pair<double, double> dataRange(const Panel& p) {
  double lo = INFINITY, hi = -INFINITY;
  for (const Series& s : p.series)
    for (double y : s.y)
      if (std::isfinite(y)) lo = std::min(lo, y), hi = std::max(hi, y);
  if (!(lo <= hi)) return {-1, 1};
  const double pad = hi > lo ? 0.08 * (hi - lo) : std::max(1e-3, 0.1 * std::abs(hi));
  return {lo - pad, hi + pad};
}

std::string gpText(const Figure& f) {
  std::ostringstream g;
  // Taller figures for more panels, so that each stays readable.
  const int height = f.panels.size() > 1 ? 250 + 200 * static_cast<int>(f.panels.size()) : 600;
  g << "set terminal pngcairo size 1000," << height << " noenhanced font ',9'\n"
    << "set encoding utf8\n"
    << "set output " << gpString(f.name + ".png") << "\n"
    << "set datafile missing 'NaN'\n"
    // The key sits right of the frame, never over the data.
    << "set grid\nset key at screen 0.76, graph 1.0 left top Left reverse samplen 2\n"
    // Fixed margins: the panels of a figure line up whatever their key and tic widths.
    << "set lmargin at screen 0.08\nset rmargin at screen 0.74\n"
    << "set xlabel 't [s]'\n";
  const bool multi = f.panels.size() > 1;
  if (multi)
    g << "set multiplot layout " << f.panels.size() << ",1 title " << gpString(f.title) << "\n";
  else
    g << "set title " << gpString(f.title) << "\n";
  int column = 2;
  for (std::size_t i = 0; i < f.panels.size(); ++i) {
    const Panel& p = f.panels[i];
    if (multi) {
      g << "set title " << gpString(p.title) << "\n";
      // Only the bottom panel names the time axis, to leave the plots room.
      g << (i + 1 < f.panels.size() ? "unset xlabel\n" : "set xlabel 't [s]'\n");
    }
    g << "set ylabel " << gpString(p.ylabel) << "\n";
    if (p.yrange_from_data) {
      const auto [lo, hi] = dataRange(p);
      g << "set yrange [" << num(lo) << ":" << num(hi) << "]\n";
    } else {
      g << "set autoscale y\n";
    }
    g << "unset label\n";
    std::istringstream note(p.label);
    int line = 0;
    for (std::string text; std::getline(note, text); ++line)
      g << "set label " << line + 1 << " " << gpString(text) << " at screen 0.76, graph "
        << num(0.7 - 0.06 * line) << " left\n";
    g << "plot ";
    bool first = true;
    for (const Series& s : p.series) {
      g << (first ? "" : ", \\\n     ") << gpString(f.name + ".dat") << " using 1:" << column++
        << " with lines " << s.style << " title " << gpString(s.title);
      first = false;
    }
    for (std::size_t k = 0; k < p.hlines.size(); ++k) {
      g << (first ? "" : ", \\\n     ") << num(p.hlines[k].first)
        << " with lines dt 2 lw 1.5 lc rgb 'black' title "
        << (k == 0 ? gpString(p.hlines[k].second) : std::string("''"));
      first = false;
    }
    g << "\n";
  }
  if (multi) g << "unset multiplot\n";
  return g.str();
}

bool allEqual(const std::vector<double>& y, double value) {
  return std::all_of(y.begin(), y.end(), [&](double x) { return x == value; });
}

/// The rows of `tab` with t in [t0, t1], every column cut alike.
Table window(const Table& tab, double t0, double t1) {
  Table w = tab;
  const std::vector<double>& t = tab.col(csv::t.name());
  for (std::size_t c = 0; c < tab.cols.size(); ++c) {
    w.cols[c].clear();
    for (std::size_t r = 0; r < t.size(); ++r)
      if (t[r] >= t0 && t[r] <= t1) w.cols[c].push_back(tab.cols[c][r]);
  }
  return w;
}

}  // namespace

std::pair<double, double> parseWindow(const std::string& s) {
  const auto colon = s.find(':');
  try {
    if (colon == std::string::npos) throw std::invalid_argument("no colon");
    std::size_t used0 = 0, used1 = 0;
    const std::string a = s.substr(0, colon), b = s.substr(colon + 1);
    const double t0 = std::stod(a, &used0), t1 = std::stod(b, &used1);
    if (used0 != a.size() || used1 != b.size() || !(t0 < t1) || !std::isfinite(t0) ||
        !std::isfinite(t1))
      throw std::invalid_argument("shape");
    return {t0, t1};
  } catch (const std::exception&) {
    throw std::invalid_argument("--window '" + s + "': expected T0:T1 in seconds with T0 < T1, "
                                "e.g. 5:7");
  }
}

int plotRun(const std::string& csv_path, const std::string& out_dir, std::ostream& log) {
  return plotRun(csv_path, out_dir, log, PlotOptions{});
}

int plotRun(const std::string& csv_path, const std::string& out_dir, std::ostream& log,
            const PlotOptions& options) {
  Table tab;
  try {
    tab = readCsv(csv_path);
  } catch (const CsvError& e) {
    log << "walker plot: " << e.what() << "\n";
    return 2;
  }

  // Legs (F_<leg>_z, CSV = paper order) and joint numbers (q_<joint> order).
  std::vector<std::string> legs;
  std::map<std::string, int> joint_number;
  for (const std::string& c : tab.names) {
    if (const auto leg = csv::F_z.match(c)) legs.push_back(*leg);
    if (const auto joint = csv::q.match(c))
      joint_number.emplace(*joint, static_cast<int>(joint_number.size()) + 1);
  }
  const std::size_t n_right = std::max<std::size_t>(1, legs.size() / 2);
  std::vector<std::string> right(legs.begin(), legs.begin() + std::min(n_right, legs.size()));
  // Each right leg's three joints: the walker's by name, or the ones given.
  std::map<std::string, std::array<std::string, 3>> leg_joints;
  for (const std::string& leg : right)
    for (int j = 0; j < 3; ++j) leg_joints[leg][j] = leg + "_" + kLegJoints[j];
  if (!options.right_legs.empty()) {
    right.clear();
    leg_joints.clear();
    for (const PlotLeg& leg : options.right_legs) {
      right.push_back(leg.foot);
      leg_joints[leg.foot] = leg.joints;
    }
  }
  auto jointOf = [&](const std::string& leg, int j) { return leg_joints.at(leg)[j]; };

  std::vector<std::string> wanted = {csv::t.name()};
  for (const std::string& leg : right) {
    wanted.push_back(csv::F_z.name(leg));
    for (int j = 0; j < 3; ++j)
      for (const csv::Column* c : {&csv::q, &csv::qdes, &csv::qd, &csv::tau, &csv::taupss})
        wanted.push_back(c->name(jointOf(leg, j)));
  }
  for (const csv::Column* c : {&csv::com_vx, &csv::com_vy, &csv::com_vz, &csv::sigma})
    wanted.push_back(c->name());
  // (36)'s outputs (kappa, f_v, p_s) are columns only of a run of (36): figs. 10 and 11 use
  // them where they are there.
  std::vector<std::string> missing = missingColumns(tab, wanted);
  if (legs.empty()) missing.push_back(csv::F_z.name("<leg>") + " (no leg force column at all)");
  if (!missing.empty()) {
    std::string list;
    for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
    log << "walker plot: " << csv_path << ": missing column" << (missing.size() > 1 ? "s " : " ")
        << list << " (a trajectory CSV of `walker simulate --out`, columns in README.md; for a "
           "robot whose legs are not the walker's, give its model file with --morphology)\n";
    return 2;
  }

  if (options.window) {
    const auto [t0, t1] = *options.window;
    tab = window(tab, t0, t1);
    if (tab.rows() == 0) {
      log << "walker plot: " << csv_path << ": no row has t in the window [" << num(t0) << ", "
          << num(t1) << "] s\n";
      return 2;
    }
  }

  const fs::path dir(out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    log << "walker plot: cannot create the output directory " << out_dir
        << (ec ? ": " + ec.message() : std::string()) << "\n";
    return 2;
  }

  const std::vector<double>& t = tab.col(csv::t.name());
  const std::size_t rows = tab.rows();
  auto jointTitle = [&](const std::string& leg, int j) {
    const std::string name = jointOf(leg, j);
    return "q" + std::to_string(joint_number.count(name) ? joint_number.at(name) : 0) + " " + name;
  };
  const std::string& rear_right = right.front();
  const std::string& front_right = right.back();
  std::string right_names;
  for (const std::string& leg : right) right_names += (right_names.empty() ? "" : ", ") + leg;
  const std::string seen = options.seen_label.empty() ? "seen by the law" : options.seen_label;

  std::vector<Figure> figs;
  std::vector<std::pair<std::string, std::string>> skipped;  // figure, why

  // Figs. 3, 4: joint tracking.
  auto tracking = [&](const std::string& name, const std::string& leg, const std::string& what) {
    Figure f{name, "Joint position tracking during walking (" + what + " leg " + leg + ")", {}};
    for (int j = 0; j < 3; ++j) {
      const std::string jn = jointOf(leg, j);
      // The walker's joints by their role; a robot's legs by their joints' names only.
      const std::string role =
          options.right_legs.empty() ? std::string(" (") + kLegJointTitles[j] + ")" : "";
      Panel p{jointTitle(leg, j) + role, "angle [rad]"};
      p.series.push_back({"q " + jn, tab.col(csv::q.name(jn)), "lw 1.5 " + colour(0)});
      p.series.push_back({"q_d " + jn, tab.col(csv::qdes.name(jn)), "lw 1.5 dt 2 " + colour(1)});
      f.panels.push_back(std::move(p));
    }
    figs.push_back(std::move(f));
  };
  tracking("fig03_tracking_rear_right", rear_right, "rear right");
  tracking("fig04_tracking_front_right", front_right, "front right");

  // Fig. 5: vertical ground reaction forces as the controller read them (the paper plots
  // its pressure pads), the simulated ones beside them.  One panel per right leg.
  {
    Figure f{"fig05_grf_right",
             "Vertical ground reaction forces (right legs: " + right_names + ")", {}};
    for (std::size_t k = 0; k < right.size(); ++k) {
      Panel p{"leg " + right[k], "F_z [N]"};
      const std::string seen_col = csv::seen_F_z.name(right[k]);
      if (tab.has(seen_col))
        p.series.push_back({"F_z " + right[k] + " (" + seen + ")", tab.col(seen_col),
                            "lw 1.5 " + colour(k)});
      p.series.push_back({"F_z " + right[k] + " (simulated)", tab.col(csv::F_z.name(right[k])),
                          tab.has(seen_col) ? kReference : "lw 1.5 " + colour(k)});
      f.panels.push_back(std::move(p));
    }
    figs.push_back(std::move(f));
  }

  // Figs. 6, 8: joint velocities and torques, one panel per right leg.
  auto perJoint = [&](const std::string& name, const std::string& title, const csv::Column& column,
                      const std::string& symbol, const std::string& ylabel) {
    Figure f{name, title + " (right legs: " + right_names + ")", {}};
    for (const std::string& leg : right) {
      Panel p{"leg " + leg, ylabel};
      for (int j = 0; j < 3; ++j)
        p.series.push_back({symbol + " " + jointTitle(leg, j),
                            tab.col(column.name(jointOf(leg, j))), "lw 1.5 " + colour(j)});
      f.panels.push_back(std::move(p));
    }
    figs.push_back(std::move(f));
  };
  perJoint("fig06_joint_velocities_right", "Joint velocities", csv::qd, "qdot", "rate [rad/s]");

  // Fig. 7: the CoM velocity the controller estimated (the paper's), the exact one beside
  // it.  One panel per axis.
  {
    Figure f{"fig07_com_velocity", "Cartesian CoM velocity (Ground frame)", {}};
    const csv::Column* seen_v[3] = {&csv::seen_com_vx, &csv::seen_com_vy, &csv::seen_com_vz};
    const csv::Column* com_v[3] = {&csv::com_vx, &csv::com_vy, &csv::com_vz};
    int k = 0;
    for (const char* a : {"x", "y", "z"}) {
      Panel p{std::string("v_c,") + a, "velocity [m/s]"};
      const std::string seen_col = seen_v[k]->name();
      if (tab.has(seen_col))
        p.series.push_back({std::string("v_c,") + a + " (" + seen + ")", tab.col(seen_col),
                            "lw 1.5 " + colour(k)});
      p.series.push_back({std::string("v_c,") + a + " (simulated)",
                          tab.col(com_v[k]->name()),
                          tab.has(seen_col) ? kReference : "lw 1.5 " + colour(k)});
      ++k;
      f.panels.push_back(std::move(p));
    }
    figs.push_back(std::move(f));
  }

  perJoint("fig08_torques_right", "Joint torques (input signals)", csv::tau, "tau", "torque [N m]");

  // Fig. 9: total PSS torque per right leg; the budget's bound as a note and, where it
  // falls inside the data's range, as lines (the y range is the data's).
  {
    Figure f{"fig09_pss_torque_right",
             "Total power shaping signal torque, sum of taupss over each leg's joints (right legs)",
             {}};
    Panel p{"", "PSS torque [N m]"};
    bool any = false;
    for (std::size_t k = 0; k < right.size(); ++k) {
      std::vector<double> sum(rows, 0.0);
      for (int j = 0; j < 3; ++j) {
        const auto& c = tab.col(csv::taupss.name(jointOf(right[k], j)));
        for (std::size_t r = 0; r < rows; ++r) sum[r] += c[r];
      }
      any = any || !allEqual(sum, 0.0);
      p.series.push_back({"sum taupss " + right[k], std::move(sum), "lw 1.5 " + colour(k)});
    }
    p.yrange_from_data = true;
    if (options.pss_budget > 0) {
      const double bound = 3 * options.pss_budget;
      const auto [lo, hi] = dataRange(p);
      const bool inside = (bound >= lo && bound <= hi) || (-bound >= lo && -bound <= hi);
      p.label = "bound on |sum|: 3 x tau_pss,max\n= " + num(bound) + " N m" +
                (inside ? "" : "\n(outside this range)");
      if (inside) {
        p.hlines.push_back({bound, "bound"});
        p.hlines.push_back({-bound, "bound"});
      }
    }
    f.panels.push_back(std::move(p));
    if (any)
      figs.push_back(std::move(f));
    else
      skipped.push_back({f.name, "every taupss_ column is zero: the run's law has no PSS "
                                 "(law pd) or it never acted"});
  }

  namespace out36 = control::law36_output;  // (36)'s columns, where the run is of (36)
  // Fig. 10: f_v - p_s (the applied σ of law (36)), and its two parts in panels of their
  // own, so that curves which coincide where the budget does not bind stay apart.
  {
    const bool has_sigma = !allEqual(tab.col(csv::sigma.name()), 0.0);
    const bool has_fv = tab.has(out36::f_v) && tab.has(out36::p_s) &&
                        (!allEqual(tab.col(out36::f_v), 0.0) || !allEqual(tab.col(out36::p_s), 0.0));
    Figure f{"fig10_fv_minus_ps",
             has_fv ? "Power signal f_v - p_s (the applied sigma of law (36))"
                    : "Power signal sigma (no f_v, p_s: the law is not (36))",
             {}};
    if (has_sigma) {
      Panel p{has_fv ? "f_v - p_s, the PSS power applied" : "sigma, the PSS power applied",
              "power [W]"};
      p.series.push_back({has_fv ? "f_v - p_s" : "sigma", tab.col(csv::sigma.name()), "lw 1.5 " + colour(0)});
      f.panels.push_back(std::move(p));
    }
    if (has_fv) {
      Panel a{"f_v, the power law (36) asks for", "power [W]"};
      a.series.push_back({"f_v", tab.col(out36::f_v), "lw 1.5 " + colour(1)});
      f.panels.push_back(std::move(a));
      Panel b{"p_s = f_v - sigma, withheld by the PSS budget", "power [W]"};
      b.series.push_back({"p_s", tab.col(out36::p_s), "lw 1.5 " + colour(2)});
      f.panels.push_back(std::move(b));
    }
    if (f.panels.empty())
      skipped.push_back({f.name, "sigma, f_v and p_s are zero throughout: the run's law has "
                                 "no PSS (law pd)"});
    else
      figs.push_back(std::move(f));
  }

  // Fig. 11: stiffness modulation (and the effective gain it gives, in its own panel).
  {
    Figure f{"fig11_kappa", "Proportional gain modulation", {}};
    const bool has_kappa = tab.has(out36::kappa);
    if (has_kappa) {
      Panel p{"stiffness modulation kappa, K_P = kappa K_P,nom", "kappa [-]"};
      p.series.push_back({"kappa", tab.col(out36::kappa), "lw 2 " + colour(0)});
      f.panels.push_back(std::move(p));
    }
    if (has_kappa && options.kp_nominal > 0) {
      std::vector<double> kp = tab.col(out36::kappa);
      for (double& x : kp) x *= options.kp_nominal;
      Panel g{"effective proportional gain (K_P,nom = " + num(options.kp_nominal) + " N m/rad)",
              "K_P [N m/rad]"};
      g.series.push_back({"K_P = kappa x K_P,nom", std::move(kp), "lw 2 " + colour(1)});
      f.panels.push_back(std::move(g));
    }
    if (!has_kappa)
      skipped.push_back({f.name, "no kappa column: the run's law is not (36), the only law "
                                 "that modulates its stiffness"});
    else if (allEqual(tab.col(out36::kappa), 1.0) &&
             (!tab.has(out36::f_v) || allEqual(tab.col(out36::f_v), 0.0)))
      skipped.push_back({f.name, "kappa is 1 throughout and f_v is zero: the PSS never acted"});
    else
      figs.push_back(std::move(f));
  }

  try {
    for (const Figure& f : figs) {
      io::writeFileAtomically(dir / (f.name + ".dat"), datText(f, t));
      io::writeFileAtomically(dir / (f.name + ".gp"), gpText(f));
    }
  } catch (const std::exception& e) {
    log << "walker plot: " << e.what() << "\n";
    return 2;
  }
  for (const auto& [name, why] : skipped) log << "skipped " << name << ": " << why << "\n";

  if (io::findProgram(options.gnuplot).empty()) {
    log << "walker plot: gnuplot (`" << options.gnuplot << "`) not found: no PNGs; the .dat and "
        << ".gp files are in " << out_dir << " (Debian: apt-get install gnuplot-nox)\n";
    return 1;
  }
  int status = 0;
  for (const Figure& f : figs) {
    const std::string problem = io::runGnuplot(options.gnuplot, dir, f.name, dir);
    if (problem.empty()) {
      log << "wrote " << (dir / (f.name + ".png")).string() << "\n";
    } else {
      log << "walker plot: " << problem << "\n";
      status = 1;
    }
  }
  return status;
}

}  // namespace walker::apps
