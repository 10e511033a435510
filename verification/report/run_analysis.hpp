// What a run did, from its recorded trajectory: the trunk's height and attitude, the foot
// forces, the contact subsystem's bookkeeping, and for a walking run (the crawl gait) the
// tracking error per leg, the peak torques, the distance walked and how each foot met the
// ground in the stance phases of the gait's schedule.  `walker simulate` prints it.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <walker/controller/gait.hpp>
#include <walker/verification/simulation/sample.hpp>

namespace walker::verify {

/// How one foot met the ground over the stance phases of the gait's schedule.
///
/// The stance phases counted are the schedule's (control::CrawlGait::inSwing) that begin
/// with a touch-down at or after the end of the fade-in (the stance the feet stand in when
/// the gait starts has no touch-down), cut at the end of the run.  The foot carries load
/// at a sample when its vertical force exceeds the threshold (WalkingOptions).  A
/// touch-down is a sample where the foot carries load and did not at the sample before;
/// those from the middle of the swing before a phase to the phase's end count for it (a
/// foot that lands early lands for the stance it begins).  Both are seen at the output
/// samples: contact that breaks and closes again within one output interval is missed.
struct FootStance {
  std::string leg;
  int phases = 0;  ///< stance phases counted
  double touchdowns_per_phase = std::numeric_limits<double>::quiet_NaN();  ///< their mean
  /// Mean over the phases of the fraction of each phase's samples with the foot loaded.
  double loaded_fraction = std::numeric_limits<double>::quiet_NaN();
};

struct WalkingAnalysis {
  std::vector<double> tracking_rms;  ///< per leg: RMS of q_d - q over its joints, t >= ramp [rad]
  double peak_tau = 0;               ///< max |τ| over joints and samples [N m]
  int peak_joint = -1;               ///< where (a joint index), -1 when every τ is 0
  double peak_tau_pss = 0;           ///< max |τ_pss| [N m]
  double max_tilt = 0;               ///< max of |roll| and |pitch| [rad]
  double lowest_trunk = 0;           ///< min trunk height [m]
  double dx = 0, dy = 0;             ///< CoM displacement, first to last sample [m]
  double speed = 0;                  ///< dx over the run's end time [m/s]
  std::vector<FootStance> stance;    ///< per leg, the geometry's order
};

struct RunAnalysis {
  double z_start = 0, z_end = 0;       ///< trunk height [m]
  double z_range_late = 0;             ///< its range over the second half of the duration [m]
  double roll_end = 0, pitch_end = 0;  ///< [rad]
  std::vector<double> foot_fz_end;     ///< per foot, vertical force at the end [N]
  double fz_end = 0;                   ///< their sum [N]
  int feet_in_contact_end = 0;
  /// W_c + ΔPE_contact + E_dissipated over the run (not gated: docs/theory.md section 5,
  /// check 1) [J].
  double contact_books = 0;
  std::optional<WalkingAnalysis> walking;
};

struct WalkingOptions {
  control::GaitGeometry geometry;  ///< the legs the gait ran on
  control::GaitParams params;
  double load_threshold = 0;  ///< a foot carries load above this vertical force [N]
};

/// The analysis of a run's samples (at least one) over `duration`, which ended at `t_end`;
/// with `walking`, that of the crawl gait's run too.
RunAnalysis analyseRun(const std::vector<sim::Sample>& samples, double duration, double t_end,
                       const std::optional<WalkingOptions>& walking = std::nullopt);

/// The stance figures of every leg alone (analyseRun's WalkingAnalysis::stance).
std::vector<FootStance> stanceContacts(const std::vector<sim::Sample>& samples,
                                       const control::CrawlGait& gait, double load_threshold);

}  // namespace walker::verify
