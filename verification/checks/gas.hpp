// GAS, observed (docs/theory.md section 5, check 5): over one trial's samples, two separate
// questions.  Does the motion die out (the kinetic energy and V̇ fall to rest, or a limit
// cycle persists, with its amplitude and frequency)?  And is where it rests the desired
// equilibrium (|e|∞ below e_tol)?  When the trial does not converge the analysis names the
// cause: flight, energy pumped in through the base-rotation residual W_rot, a limit cycle,
// an offset at rest (the legs' load held by K_P e), or motion still going at the end.
// Pure: no Simbody.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <walker/core/enum_names.hpp>
#include <walker/verification/simulation/sample.hpp>

namespace walker::verify {

struct GasOptions {
  double e_tol = 0.02;        ///< |e|∞ bound [rad]
  double u_tol = 0.05;        ///< |u| bound, regulation laws only
  bool tracking = false;      ///< judged on |e| alone (tracking) or on |e| and |u|
  double robot_energy = 1.0;  ///< m g h [J]: rest means KE below rest_fraction · m g h
  double rest_fraction = 1e-4;
  double window = 0.2;        ///< the final fraction of the trial that decides rest
  bool W_rot_applies = false; ///< W_rot is a term of the law's balance ((27), (36))
};

/// Why a trial did not converge: the term of the law's balance that fed energy in over the
/// trial while the motion went on (pumped_*), else the state the motion ended in.
enum class GasCause {
  none, pumped_by_W_rot, pumped_by_Pi_hold, pumped_by_Pi_eps, flight, limit_cycle,
  offset_at_rest, joints_chatter, energy_grows, still_moving
};
constexpr EnumNames<GasCause, 10> enumNames(GasCause) {
  return {"cause_kind",
          {{{GasCause::none, ""},
            {GasCause::pumped_by_W_rot, "pumped by W_rot"},
            {GasCause::pumped_by_Pi_hold, "pumped by Pi_hold"},
            {GasCause::pumped_by_Pi_eps, "pumped by Pi_eps"},
            {GasCause::flight, "flight"},
            {GasCause::limit_cycle, "limit cycle"},
            {GasCause::offset_at_rest, "offset at rest"},
            {GasCause::joints_chatter, "joints chatter at rest"},
            {GasCause::energy_grows, "energy grows"},
            {GasCause::still_moving, "still moving"}}}};
}

struct GasResult {
  bool ran = false;
  bool gating = false;
  bool converged = false;   ///< reached the bounds and stayed there to the end
  double time = std::numeric_limits<double>::quiet_NaN();  ///< from when it stayed [s]
  bool at_rest = false;     ///< the motion died out over the final window
  double final_ke = 0;      ///< max KE over the final window [J]
  double final_vdot = 0;    ///< mean V̇ over the final window [W]
  double e_inf_end = 0;     ///< |e|∞ at the end [rad]
  /// λ of V(t) - V(T) ≈ (V(0) - V(T)) e^{-λ t}, fitted where V is still above V(T) by 5 %
  /// of its fall [1/s]; NaN when V did not fall.
  double decay_rate = std::numeric_limits<double>::quiet_NaN();
  bool limit_cycle = false;
  double cycle_amplitude = 0;  ///< half the trunk height's peak-to-peak over the window [m]
  double cycle_frequency = 0;  ///< from its mean crossings [Hz]
  double W_rot_rate = 0;       ///< mean P_rot over the window [W]
  /// Why not converged (none when it did): a kind (GasCause), and the words with the
  /// numbers (the state the motion ended in, after a pumping source).
  GasCause cause_kind = GasCause::none;
  std::string cause;
  /// The kind's name ("" when converged), as rows and the summary write it.
  std::string causeName() const { return enumToString(cause_kind); }
};

/// At least two samples.
GasResult analyseGas(const std::vector<sim::Sample>& samples, const GasOptions& opt);

}  // namespace walker::verify
