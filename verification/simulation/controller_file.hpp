// Controller files: gains and law (36)'s variable-impedance parameters, as JSON.
//
//   {"gains": {"K_P": 2.0, "K_D": 0.05, "K_j": 1e-3,       // a number for every joint,
//              "K_F": 1e-3, "K_c": 1e-3},                   // or an array (n, n, n, 6, 3)
//    "law36": {"kappa_min": 0.2, "kappa_rate_max": 50, "kappa_rise_max": 1}}
//
// Both objects and every key in them are optional (missing keys keep the defaults of
// control::Gains::defaults and control::Law36Params); unknown keys are errors.  Units:
// K_P [N m/rad], K_D [N m s/rad], K_j [W/rad^2], K_F on u_b = [ω; v], K_c [W s^2/m^2].
// Ranges (every problem is reported with its JSON path, e.g. /gains/K_P/0): K_P in
// (0, 1e4], K_D in (0, 1e3], K_j, K_F and K_c in [0, 1e3]; kappa_min in (0, 1],
// kappa_rate_max and kappa_rise_max in (0, 1e6].  The file is read like every JSON input
// (core/json_reader.hpp): a regular file of at most 16 MiB, nested at most 64 deep.
#pragma once

#include <string>

#include <walker/controller/laws.hpp>

namespace walker::model {
struct Morphology;
}

namespace walker::verify {

struct ControllerFile {
  control::Gains gains;
  control::Law36Params law36;
  /// defaultController only: the factor the sampled loop's bound put on a general robot's
  /// K_D (1: none).
  double kd_scale = 1;
};

/// Parses controller JSON for n joints; throws std::invalid_argument listing every
/// problem with its JSON path ("<source>: N problem(s) in the controller file: ...").
ControllerFile parseControllerFile(const std::string& json_text, int n, const std::string& source);
ControllerFile loadControllerFile(const std::string& path, int n);

/// What the default gains of a general robot are computed from (docs/theory.md section
/// 4.1): its mass, feet, leg length and leg mass.
struct GainRule {
  double mass = 0;       ///< m, every body [kg]
  int feet = 0;          ///< n
  double leg_length = 0; ///< l: hip to foot centre at the posture, mean over the feet [m]
  double leg_mass = 0;   ///< the bodies of one leg, mean over the feet [kg]
  double K_P = 0;        ///< m g l / (n sag), every joint [N m/rad]
  /// Each joint's reflected inertia: what it moves (the bodies beyond it) about its axis at
  /// the posture, each body's own inertia plus its mass at its centre's distance from the
  /// axis [kg m^2] (a prismatic joint: their mass [kg]).
  Eigen::VectorXd inertia;
  Eigen::VectorXd K_D;   ///< 2 zeta sqrt(K_P inertia_j), per joint [N m s/rad]
};
/// The largest static sag angle the rule allows [rad] and the damping ratio it gives.
constexpr double kGainRuleSag = 0.02;
constexpr double kGainRuleDamping = 1.0;
/// The rule for `m`: a leg is the joints of a foot's chain (model::footChain) that no
/// other foot's chain shares (a trunk joint is not a leg's), its hip the first of them.
/// K_P is 0 for a robot without a leg (no foot, or every foot on the base).
GainRule gainRule(const model::Morphology& m);

/// The gains a robot runs with when no controller file gives them: for the walker (a
/// preset or a walker model file) control::Gains::defaults(n), the paper's numbers; for a
/// general robot (model import-urdf's) K_P and K_D of gainRule, K_j, K_F, K_c the
/// defaults.  Law (36)'s parameters are the defaults.  For a control loop sampled every
/// `control_period` seconds (0: continuous), a general robot's K_D is scaled down, every
/// joint alike, until the held damper with the feet held moves the joint rates by at most
/// kHeldDampingBound per period (heldDampingRadius(m, K_D, T, true) <= 1, before rounding;
/// docs/theory.md section 4.4); ControllerFile::kd_scale says by how much.
ControllerFile defaultController(const model::Morphology& m, double control_period = 0);
constexpr double kHeldDampingBound = 1.0;

/// The gains as rows, summaries and reports write them: "K_P 60, K_D 1.5, K_j 0.001,
/// K_F 0.001, K_c 0.001", a vector whose entries are all equal as one number, another as
/// [a, b, ...], every number in its shortest exact form; then "; law36 kappa_min 0.3, ..."
/// when law (36)'s parameters are not the defaults.
std::string gainsText(const control::Gains& g, const control::Law36Params& law36 = {});

}  // namespace walker::verify
