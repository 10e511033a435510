#include "apps/plot.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace walker::apps {

namespace {

namespace fs = std::filesystem;

constexpr const char* kLegJoints[3] = {"hip_yaw", "hip_pitch", "knee"};
constexpr const char* kLegJointTitles[3] = {"hip yaw", "hip pitch", "knee"};

class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Table {
  std::vector<std::string> names;
  std::map<std::string, std::size_t> index;
  std::vector<std::vector<double>> cols;

  bool has(const std::string& c) const { return index.count(c) != 0; }
  const std::vector<double>& col(const std::string& c) const { return cols.at(index.at(c)); }
  std::size_t rows() const { return cols.empty() ? 0 : cols[0].size(); }
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

Table readCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CsvError(path + ": cannot open the file for reading");
  Table t;
  std::string line;
  if (!std::getline(in, line) || trim(line).empty())
    throw CsvError(path + ": empty file (expected a header line of column names, README.md)");
  t.names = split(line);
  for (std::size_t i = 0; i < t.names.size(); ++i) {
    if (t.names[i].empty())
      throw CsvError(path + ": line 1: column " + std::to_string(i + 1) + " has no name");
    if (!t.index.emplace(t.names[i], i).second)
      throw CsvError(path + ": line 1: column name \"" + t.names[i] + "\" appears twice");
  }
  t.cols.assign(t.names.size(), {});
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const std::vector<std::string> f = split(line);
    if (f.size() != t.names.size())
      throw CsvError(path + ": line " + std::to_string(line_no) + ": " +
                     std::to_string(f.size()) + " fields, the header has " +
                     std::to_string(t.names.size()));
    for (std::size_t i = 0; i < f.size(); ++i) {
      const char* s = f[i].c_str();
      char* end = nullptr;
      errno = 0;
      const double x = std::strtod(s, &end);
      if (f[i].empty() || *end != '\0')
        throw CsvError(path + ": line " + std::to_string(line_no) + ", column " +
                       t.names[i] + ": \"" + f[i] + "\" is not a number");
      t.cols[i].push_back(x);
    }
  }
  if (t.rows() == 0) throw CsvError(path + ": no data rows after the header");
  return t;
}

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// A single-quoted gnuplot string.
std::string gpString(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

std::string num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

bool commandExists(const std::string& command) {
  return std::system(("command -v " + shellQuote(command) + " >/dev/null 2>&1").c_str()) == 0;
}

// ---------------------------------------------------------------------------------------
// Figures

struct Series {
  std::string title;
  std::vector<double> y;
  std::string style;  // gnuplot line style options
};

struct Panel {
  std::string title, ylabel;
  std::vector<Series> series;
  std::vector<std::pair<double, std::string>> hlines;  // constant lines: value, title
};

struct Figure {
  std::string name, title;
  std::vector<Panel> panels;
};

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                          "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string colour(std::size_t i) { return std::string("lc rgb '") + kColours[i % 8] + "'"; }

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

std::string gpText(const Figure& f) {
  std::ostringstream g;
  g << "set terminal pngcairo size 1000,600 noenhanced font ',9'\n"
    << "set encoding utf8\n"
    << "set output " << gpString(f.name + ".png") << "\n"
    << "set datafile missing 'NaN'\n"
    << "set grid\nset key outside right top\n"
    // Fixed margins: the panels of a figure line up whatever their key and tic widths.
    << "set lmargin at screen 0.08\nset rmargin at screen 0.76\n"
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
    g << "plot ";
    bool first = true;
    for (const Series& s : p.series) {
      g << (first ? "" : ", \\\n     ") << gpString(f.name + ".dat") << " using 1:" << column++
        << " with lines " << s.style << " title "
        << gpString(s.title);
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

void writeFile(const fs::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

/// Runs gnuplot on DIR/<name>.gp; "" on success, else the problem.
std::string runGnuplot(const std::string& gnuplot, const fs::path& dir, const std::string& name) {
  const std::string cmd = "cd " + shellQuote(dir.string()) + " && " + shellQuote(gnuplot) + " " +
                          shellQuote(name + ".gp") + " >" + shellQuote(name + ".log") + " 2>&1";
  const int rc = std::system(cmd.c_str());
  const fs::path png = dir / (name + ".png");
  std::error_code ec;
  if (rc != 0 || !fs::exists(png) || fs::file_size(png, ec) == 0)
    return "gnuplot failed on " + (dir / (name + ".gp")).string() + " (exit status " +
           std::to_string(WIFEXITED(rc) ? WEXITSTATUS(rc) : rc) + "; see " +
           (dir / (name + ".log")).string() + ")";
  return "";
}

}  // namespace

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
    if (c.size() > 4 && c.compare(0, 2, "F_") == 0 && c.compare(c.size() - 2, 2, "_z") == 0)
      legs.push_back(c.substr(2, c.size() - 4));
    if (c.size() > 2 && c.compare(0, 2, "q_") == 0)
      joint_number.emplace(c.substr(2), static_cast<int>(joint_number.size()) + 1);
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

  std::vector<std::string> missing;
  auto need = [&](const std::string& c) {
    if (!tab.has(c) && std::find(missing.begin(), missing.end(), c) == missing.end())
      missing.push_back(c);
  };
  need("t");
  if (legs.empty()) missing.push_back("F_<leg>_z (no leg force column at all)");
  for (const std::string& leg : right) {
    need("F_" + leg + "_z");
    for (int j = 0; j < 3; ++j)
      for (const char* prefix : {"q_", "qdes_", "qd_", "tau_", "taupss_"})
        need(prefix + jointOf(leg, j));
  }
  for (const char* c : {"com_vx", "com_vy", "com_vz", "sigma", "f_v", "p_s", "kappa"}) need(c);
  if (!missing.empty()) {
    std::string list;
    for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
    log << "walker plot: " << csv_path << ": missing column" << (missing.size() > 1 ? "s " : " ")
        << list << " (a trajectory CSV of `walker simulate --out`, columns in README.md; for a robot "
           "whose legs are not the walker's, give its model file with --morphology)\n";
    return 2;
  }

  const fs::path dir(out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    log << "walker plot: cannot create the output directory " << out_dir
        << (ec ? ": " + ec.message() : std::string()) << "\n";
    return 2;
  }

  const std::vector<double>& t = tab.col("t");
  const std::size_t rows = tab.rows();
  auto jointTitle = [&](const std::string& leg, int j) {
    const std::string name = jointOf(leg, j);
    return "q" + std::to_string(joint_number.count(name) ? joint_number.at(name) : 0) + " " + name;
  };
  const std::string& rear_right = right.front();
  const std::string& front_right = right.back();
  std::string right_names;
  for (const std::string& leg : right) right_names += (right_names.empty() ? "" : ", ") + leg;

  std::vector<Figure> figs;

  // Figs. 3, 4: joint tracking.
  auto tracking = [&](const std::string& name, const std::string& leg, const std::string& what) {
    Figure f{name, "Joint position tracking during walking (" + what + " leg " + leg + ")", {}};
    for (int j = 0; j < 3; ++j) {
      const std::string jn = jointOf(leg, j);
      // The walker's joints by their role; a robot's legs by their joints' names only.
      const std::string role =
          options.right_legs.empty() ? std::string(" (") + kLegJointTitles[j] + ")" : "";
      Panel p{jointTitle(leg, j) + role, "angle [rad]", {}, {}};
      p.series.push_back({"q " + jn, tab.col("q_" + jn), "lw 1.5 " + colour(0)});
      p.series.push_back({"q_d " + jn, tab.col("qdes_" + jn), "lw 1.5 dt 2 " + colour(1)});
      f.panels.push_back(std::move(p));
    }
    figs.push_back(std::move(f));
  };
  tracking("fig03_tracking_rear_right", rear_right, "rear right");
  tracking("fig04_tracking_front_right", front_right, "front right");

  // Fig. 5: vertical ground reaction forces.
  {
    Figure f{"fig05_grf_right", "Vertical ground reaction forces (right legs: " + right_names + ")", {}};
    Panel p{"", "F_z [N]", {}, {}};
    for (std::size_t k = 0; k < right.size(); ++k)
      p.series.push_back({"F_z " + right[k], tab.col("F_" + right[k] + "_z"), "lw 1.5 " + colour(k)});
    f.panels.push_back(std::move(p));
    figs.push_back(std::move(f));
  }

  // Figs. 6, 8: joint velocities and torques, one panel per right leg.
  auto perJoint = [&](const std::string& name, const std::string& title, const char* prefix,
                      const std::string& symbol, const std::string& ylabel) {
    Figure f{name, title + " (right legs: " + right_names + ")", {}};
    for (const std::string& leg : right) {
      Panel p{"leg " + leg, ylabel, {}, {}};
      for (int j = 0; j < 3; ++j)
        p.series.push_back({symbol + " " + jointTitle(leg, j),
                            tab.col(prefix + jointOf(leg, j)), "lw 1.5 " + colour(j)});
      f.panels.push_back(std::move(p));
    }
    figs.push_back(std::move(f));
  };
  perJoint("fig06_joint_velocities_right", "Joint velocities", "qd_", "qdot", "rate [rad/s]");

  // Fig. 7: CoM velocity.
  {
    Figure f{"fig07_com_velocity", "Cartesian CoM velocity (Ground frame)", {}};
    Panel p{"", "velocity [m/s]", {}, {}};
    int k = 0;
    for (const char* c : {"com_vx", "com_vy", "com_vz"})
      p.series.push_back({c, tab.col(c), "lw 1.5 " + colour(k++)});
    f.panels.push_back(std::move(p));
    figs.push_back(std::move(f));
  }

  perJoint("fig08_torques_right", "Joint torques (input signals)", "tau_", "tau", "torque [N m]");

  // Fig. 9: total PSS torque per right leg.
  {
    Figure f{"fig09_pss_torque_right",
             "Total power shaping signal torque, sum of taupss over each leg's joints (right legs)",
             {}};
    Panel p{"", "PSS torque [N m]", {}, {}};
    for (std::size_t k = 0; k < right.size(); ++k) {
      std::vector<double> sum(rows, 0.0);
      for (int j = 0; j < 3; ++j) {
        const auto& c = tab.col("taupss_" + jointOf(right[k], j));
        for (std::size_t r = 0; r < rows; ++r) sum[r] += c[r];
      }
      p.series.push_back({"sum taupss " + right[k], std::move(sum), "lw 1.5 " + colour(k)});
    }
    if (options.pss_budget > 0) {
      const double bound = 3 * options.pss_budget;
      const std::string label = "bound +-3 x tau_pss,max = +-" + num(bound) + " N m";
      p.hlines.push_back({bound, label});
      p.hlines.push_back({-bound, label});
    }
    f.panels.push_back(std::move(p));
    figs.push_back(std::move(f));
  }

  // Fig. 10: f_v - p_s.
  {
    Figure f{"fig10_fv_minus_ps", "Power signal f_v - p_s (the applied sigma of law (36))", {}};
    Panel p{"", "power [W]", {}, {}};
    p.series.push_back({"f_v - p_s (sigma)", tab.col("sigma"), "lw 2 " + colour(0)});
    p.series.push_back({"f_v", tab.col("f_v"), "lw 1 dt 2 " + colour(1)});
    p.series.push_back({"p_s", tab.col("p_s"), "lw 1 dt 3 " + colour(2)});
    f.panels.push_back(std::move(p));
    figs.push_back(std::move(f));
  }

  // Fig. 11: stiffness modulation (and the effective gain it gives, in its own panel).
  {
    Figure f{"fig11_kappa", "Proportional gain modulation", {}};
    Panel p{"stiffness modulation kappa, K_P = kappa K_P,nom", "kappa [-]", {}, {}};
    p.series.push_back({"kappa", tab.col("kappa"), "lw 2 " + colour(0)});
    f.panels.push_back(std::move(p));
    if (options.kp_nominal > 0) {
      std::vector<double> kp = tab.col("kappa");
      for (double& x : kp) x *= options.kp_nominal;
      Panel g{"effective proportional gain (K_P,nom = " + num(options.kp_nominal) + " N m/rad)",
              "K_P [N m/rad]", {}, {}};
      g.series.push_back({"K_P = kappa x K_P,nom", std::move(kp), "lw 2 " + colour(1)});
      f.panels.push_back(std::move(g));
    }
    figs.push_back(std::move(f));
  }

  try {
    for (const Figure& f : figs) {
      writeFile(dir / (f.name + ".dat"), datText(f, t));
      writeFile(dir / (f.name + ".gp"), gpText(f));
    }
  } catch (const std::exception& e) {
    log << "walker plot: " << e.what() << "\n";
    return 2;
  }

  if (!commandExists(options.gnuplot)) {
    log << "walker plot: gnuplot (`" << options.gnuplot << "`) not found: no PNGs; the .dat and "
        << ".gp files are in " << out_dir << " (Debian: apt-get install gnuplot-nox)\n";
    return 1;
  }
  int status = 0;
  for (const Figure& f : figs) {
    const std::string problem = runGnuplot(options.gnuplot, dir, f.name);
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
