// Linear stability studies of a run specification (docs/theory.md section 8.3): the law's
// equilibrium and the eigenvalues there; the decisive experiment that checks them (a
// simulation from the equilibrium displaced along the dominant mode, whose observed growth
// rate must match the eigenvalue's real part); and a map of the largest real part over a
// grid of gains.  `walker stability` prints them; the suites' reports use the same code.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <walker/model/morphology.hpp>
#include <walker/verification/oracle/stability.hpp>
#include <walker/verification/simulation/equilibrium.hpp>
#include <walker/verification/simulation/run_spec.hpp>

namespace walker::verify {

/// The law's equilibrium and its linearization, for a run specification (its law, gains,
/// reference frozen at t = 0, PSS, mechanics; evaluated in continuous mode without sensor
/// models, whatever the spec's mode and tier).
struct StabilityPoint {
  EquilibriumResult equilibrium;
  double trunk_height = 0;  ///< of the base at the equilibrium [m]
  std::optional<Linearization> linear;  ///< empty when the equilibrium was not found
  double maxGrowth() const;  ///< the dominant (non-neutral) Re λ, NaN without a linearization
};
StabilityPoint analyseStability(const model::Morphology& morph, const RunSpec& spec);

/// The experiment: from the equilibrium displaced by `amplitude` along the dominant mode's
/// direction, `duration` seconds of the continuous law (CPodes at `accuracy`); the
/// displacement d(t) (largest coordinate offset from the equilibrium, rad or m) and the
/// growth rate fitted to ln d(t) while the motion is linear: from when d exceeds 10 x the
/// start (or from the start, for a decaying mode) until d reaches `linear_limit` (or the
/// end).
struct GrowthObservation {
  bool ran = false;
  std::string error;           ///< why not (the run failed, or too few samples to fit)
  double predicted = 0;        ///< Re λ of the mode [1/s]
  double observed = 0;         ///< fitted [1/s]
  double t_from = 0, t_to = 0; ///< the fit's window [s]
  double d_start = 0, d_end = 0;
  std::vector<double> t, d;    ///< the displacement's history
};
GrowthObservation observeGrowth(const model::Morphology& morph, const RunSpec& spec,
                                const StabilityPoint& point, double duration,
                                double amplitude = 1e-7, double linear_limit = 1e-4,
                                double accuracy = 1e-9);

/// The dominant Re λ over a grid of scalar gains K_P (every joint) x K_D.
struct MapPoint {
  double kp = 0, kd = 0;
  bool equilibrium = false;   ///< found, with every foot loaded (compliant feet)
  double growth = 0;          ///< dominant Re λ [1/s] (NaN without an equilibrium)
  double frequency_hz = 0;
  std::string mode;           ///< its leading coordinate
};
std::vector<MapPoint> stabilityMap(const model::Morphology& morph, const RunSpec& spec,
                                   const std::vector<double>& kp, const std::vector<double>& kd);

/// `n` values from lo to hi, spaced evenly in log (n >= 2; n = 1 gives lo).
std::vector<double> logSpaced(double lo, double hi, int n);

}  // namespace walker::verify
