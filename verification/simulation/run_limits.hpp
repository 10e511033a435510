// Bounds on how a run may be configured, shared by the suite loader, `walker simulate`
// and sim::Simulation.  Values outside them are refused with a message before anything
// runs: they would run for ever (a control rate of 1e12 Hz, a duration of 1e9 s), hold
// unbounded output in memory, or make the checks meaningless (an accuracy of 0.9).
#pragma once

namespace walker::verify::limits {

/// The longest simulated time of one run [s] (almost three hours of walking).
constexpr double kMaxDuration = 1e4;
/// The shortest [s]: four control periods at the default 4 kHz.  A shorter run has no
/// second half for the checks to judge (1e-300 s printed a range of -2e12 mm).
constexpr double kMinDuration = 1e-3;
/// The most output samples of one run (duration / output interval).
constexpr double kMaxOutputSamples = 1e7;
/// Sampled-mode control rates [Hz]: a servo loop between 1 Hz and 1 MHz.
constexpr double kMinRateHz = 1;
constexpr double kMaxRateHz = 1e6;
/// Integrator accuracy.  The gating tolerance is 10 · accuracy · max(1 J, the terms): at
/// 1e-4 its floor is 1e-3 J, about 0.1 % of the m·g·h of the 1.2 kg walker standing 7.5 cm
/// high (0.88 J), so even the loosest accepted accuracy keeps the tolerance below 1 % of
/// the robot's potential energy; 0.9 would allow 9 J, ten times the energy in play.
constexpr double kMaxAccuracy = 1e-4;
/// The loosest accuracy `walker simulate` accepts for an exploratory run (gait and gain
/// iteration; `--fast`).  Above kMaxAccuracy its energy checks are printed against their
/// tolerance but do not gate (the exit status does not depend on them); the suites keep
/// kMaxAccuracy, which gates.
constexpr double kMaxExploratoryAccuracy = 1e-2;
/// Tighter than this is below what double precision can deliver over a run.
constexpr double kMinAccuracy = 1e-14;
/// The fixed step of semi-explicit-euler and semi-explicit-euler2 [s]: from 1 µs (a million
/// evaluations per simulated second) to 10 ms.  Whether a step is stable is the run's to
/// show: an unstable one ends non-finite or fails the plausibility check.
constexpr double kMinFixedStep = 1e-6;
constexpr double kMaxFixedStep = 1e-2;
/// A step budget larger than this is no budget (and would not fit the counters' range).
constexpr double kMaxSteps = 1e12;
/// The longest wall-time budget of one trial [s] (a week).
constexpr double kMaxWallSeconds = 604800;
/// Trials per family, and jobs in a whole suite.
constexpr int kMaxTrials = 100000;
constexpr double kMaxJobs = 1e6;

}  // namespace walker::verify::limits
