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
// (model/json_reader.hpp): a regular file of at most 16 MiB, nested at most 64 deep.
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
};

/// Parses controller JSON for n joints; throws std::invalid_argument listing every
/// problem with its JSON path ("<source>: N problem(s) in the controller file: ...").
ControllerFile parseControllerFile(const std::string& json_text, int n, const std::string& source);
ControllerFile loadControllerFile(const std::string& path, int n);

/// The gains a robot runs with when no controller file gives them:
/// control::Gains::defaults(n) and the default law (36) parameters.
ControllerFile defaultController(const model::Morphology& m);

/// The gains as rows, summaries and reports write them: "K_P 60, K_D 1.5, K_j 0.001,
/// K_F 0.001, K_c 0.001", a vector whose entries are all equal as one number, another as
/// [a, b, ...], every number in its shortest exact form; then "; law36 kappa_min 0.3, ..."
/// when law (36)'s parameters are not the defaults.
std::string gainsText(const control::Gains& g, const control::Law36Params& law36 = {});

}  // namespace walker::verify
