// `walker plot run.csv --out DIR`: the paper's walking figures (Figs. 3-11, section IV) as
// PNGs, from a trajectory CSV written by `walker simulate --out` (columns: README.md).
//
// For every figure DIR gets <name>.dat (the plotted columns, whitespace separated, a
// comment header naming them), <name>.gp (the gnuplot script) and, when gnuplot runs,
// <name>.png (pngcairo, 1000x600) and <name>.log (gnuplot's output):
//
//   fig03_tracking_rear_right       q and q_d of the rear right leg's three joints (3 panels)
//   fig04_tracking_front_right      the same for the front right leg
//   fig05_grf_right                 F_z of each right leg as the law saw it (seen_F_<leg>_z:
//                                   the pressure pads with --gaf pads, as the paper plots),
//                                   the simulated F_z beside it (one panel per leg)
//   fig06_joint_velocities_right    q̇ of the right legs' joints (one panel per leg)
//   fig07_com_velocity              the CoM velocity the law saw (seen_com_v*: the
//                                   estimate in the realistic tier, as the paper plots),
//                                   the simulated one beside it (one panel per axis)
//   fig08_torques_right             τ of the right legs' joints (one panel per leg)
//   fig09_pss_torque_right          Σ taupss over each right leg's joints, one curve per
//                                   leg, the y range the data's; with a PSS budget
//                                   τ_pss,max a note of the bound (joints per leg)·τ_pss,max
//                                   of such a sum, and its lines where they fall in range
//   fig10_fv_minus_ps               f_v - p_s (the applied σ of law (36): column sigma),
//                                   then f_v and p_s in panels of their own
//   fig11_kappa                     κ; with a nominal K_P also κ·K_P,nom (second panel)
//
// A figure with nothing to show is skipped, and the log says which and why: Fig. 9 when
// every taupss_ is zero, Fig. 10 when σ, f_v and p_s are, Fig. 11 when κ stays 1 and f_v
// is zero (a run of law pd skips all three).  CSVs from before the seen_ columns existed
// plot the simulated values alone.
//
// Legs are the F_<leg>_z columns in CSV order, which is the paper's order: once round the
// body counter-clockwise from the rear right, so the right legs are the first half (RR,
// FR for four legs; RR, MR, FR for six), the rear right leg is the first and the front
// right leg the last of them.  A leg's joints are <leg>_hip_yaw, <leg>_hip_pitch,
// <leg>_knee; joint numbers in the titles are the paper's (the order of the q_ columns).
// A robot whose legs are named otherwise gives its right legs in PlotOptions::right_legs
// (walker plot --morphology ROBOT.json does, from the model file).
#pragma once

#include <array>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace walker::apps {

/// A leg as the figures show it: the name of its foot (the F_<foot>_z column) and its three
/// joints from the body outward (the q_<joint> columns).
struct PlotLeg {
  std::string foot;
  std::array<std::string, 3> joints;
};

struct PlotOptions {
  /// The right legs, rear to front; empty: the walker's (the first half of the F_<leg>_z
  /// columns, joints <leg>_hip_yaw, <leg>_hip_pitch, <leg>_knee).
  std::vector<PlotLeg> right_legs;
  double pss_budget = 0;  ///< per-joint PSS torque bound [N m]; > 0 adds fig09's bound lines
  double kp_nominal = 0;  ///< nominal proportional gain K_P,nom [N m/rad]; > 0 adds κ·K_P,nom
  std::string gnuplot = "gnuplot";  ///< the gnuplot command
  /// Only the rows with t in [T0, T1] (`walker plot --window T0:T1`); none: every row.
  std::optional<std::pair<double, double>> window;
  /// What the seen_ columns are, for the legends ("pressure pads", "encoder estimate");
  /// empty: "seen by the law".
  std::string seen_label;
};

/// Parses T0:T1 (seconds, T0 < T1); throws std::invalid_argument naming the value.
std::pair<double, double> parseWindow(const std::string& s);

/// Writes the figures of the run in `csv_path` into `out_dir` (created if missing),
/// reporting to `log`.  Returns 0 when every PNG was written; 2 for an unreadable or
/// malformed CSV (the message names the file and every missing column, or the line and
/// column of a bad value), a window with no row in it, or an output directory that cannot be created; 1 when gnuplot is
/// missing (the .dat and .gp files are written all the same) or fails on a script.
int plotRun(const std::string& csv_path, const std::string& out_dir, std::ostream& log);
int plotRun(const std::string& csv_path, const std::string& out_dir, std::ostream& log,
            const PlotOptions& options);

}  // namespace walker::apps
