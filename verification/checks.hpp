// The checks of SPEC.md section 5, evaluated over the output samples of one trial.
// Pure functions of the samples and the law's declared claim (controller/laws.hpp):
// nothing here re-derives a law's balance.
//
// Tolerances come from the integrator accuracy and the magnitudes involved, never from
// trial and error.  Every integral of the ledger is a State variable under the
// integrator's relative error control, and Q is computed from the error-controlled
// q and u, so the error of a balance of terms T_1..T_m is of order accuracy × max|T_i|.
// With E_scale = 1 J as the floor (SPEC.md check 1):
//   tol(t) = 10 · accuracy · max(E_scale, |T_1(t)|, ..., |T_m(t)|).
// For check 1 the terms are E, KE, PE_gravity, W_act and W_c.  (SPEC.md writes
// max(|E|, E_scale); but E is a difference of terms that can each be many times larger
// than E, when the actuators and the contacts exchange joules, and the error of the
// difference is the sum of the terms' errors, not a fraction of the difference.)
// A check's margin is in units of its tolerance: margin = min_t (tol - violation)/tol;
// it passes iff margin >= 0.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "controller/laws.hpp"
#include "verification/sample.hpp"

namespace walker::verify {

struct CheckOptions {
  double accuracy = 1e-6;   ///< the integrator accuracy of the run
  double factor = 10.0;     ///< tolerance = factor · accuracy · scale
  double energy_scale = 1.0;///< E_scale [J]
  double e_tol = 0.02;      ///< GAS: joint error bound [rad]
  double u_tol = 0.05;      ///< GAS (regulation): bound on |u|
};

struct CheckResult {
  bool ran = false;         ///< applicable to this law and run
  bool pass = true;
  bool gating = false;
  double margin = std::numeric_limits<double>::infinity();
  double worst = 0;         ///< the violation at the worst sample [J]
  double tol = 0;           ///< the tolerance there [J]
  double t_worst = 0;       ///< its time [s]
  /// Folds one sample's violation v against tolerance tol at time t.
  void add(double violation, double tolerance, double t);
};

struct GasResult {
  bool ran = false;
  bool converged = false;
  double time = std::numeric_limits<double>::quiet_NaN();  ///< first time after which it stayed
  bool gating = false;
};

struct TrialChecks {
  CheckResult physics, closure;
  CheckResult passivity_literal, passivity_accounted;
  CheckResult lyapunov_literal, lyapunov_accounted;
  GasResult gas;
  /// How far the literal claim failed [J]: for passivity max_t (ΔQ - literal supply),
  /// for Lyapunov the total positive increase of V; 0 when it held.
  double literal_deficit = 0;
  bool gatingPassed() const;
};

/// The closure residual of the law's balance at `s` since `s0` (SPEC.md section 5):
/// ΔQ + D_j + [A_f] + [A_j] + [A_c] - supply - [W_rot] - Π - [U].
double closureResidual(const control::Claim& c, const sim::Sample& s0, const sim::Sample& s);
/// max |term| of that balance, the scale of its tolerance [J].
double closureScale(const control::Claim& c, const sim::Sample& s0, const sim::Sample& s);

/// Runs every applicable check over a trial's samples (at least two).  `tracking` says
/// whether GAS is judged on |e| alone (tracking) or on |e| and |u| (regulation).
/// The accounted forms, physics and closure gate; the literal forms and GAS gate when
/// `literal_gates` / `gas_gates` say so.
TrialChecks runChecks(const control::LawInfo& law, const std::vector<sim::Sample>& samples,
                      const CheckOptions& opt, bool literal_gates, bool gas_gates);

}  // namespace walker::verify
