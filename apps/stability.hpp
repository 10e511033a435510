// `walker stability`: the law's equilibrium, the eigenvalues of the linearized closed loop
// there, the experiment that checks them (--observe) and a map over the gains (--map-kp,
// --map-kd).  Wiring only: the analysis is verification/suite/stability_study.hpp.
#pragma once

#include <iosfwd>
#include <string>

#include <walker/verification/simulation/run_spec.hpp>

namespace walker::apps {

struct StabilityArgs {
  std::string morphology = "arachnid";
  std::string law = "eq27";
  std::string controller;  ///< a controller file (gains), or empty
  verify::RunSpec run;     ///< mechanics, PSS form and ε (the mode is always continuous)
  int modes = 5;           ///< how many eigenvalues to print, largest real part first
  double observe = 0;      ///< > 0: simulate this long from the displaced equilibrium [s]
  std::string map_kp, map_kd;  ///< LO:HI:N, log-spaced; both or neither
  std::string out;         ///< directory for the map's CSV and PNG
};

/// Runs the command, printing to `out`; returns the exit status (0 when everything asked
/// for was computed, 1 when the equilibrium or the observation failed).  Throws
/// std::invalid_argument for bad arguments.
int runStability(const StabilityArgs& args, std::ostream& out);

/// "LO:HI:N" -> (lo, hi, n), with 0 < lo <= hi and 1 <= n <= 50; `option` names it in the
/// error.
struct GridSpec {
  double lo = 0, hi = 0;
  int n = 0;
};
GridSpec parseGrid(const std::string& option, const std::string& text);

}  // namespace walker::apps
