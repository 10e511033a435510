#include <walker/verification/checks/checks.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <sstream>
#include <stdexcept>

#include <walker/controller/demand.hpp>
#include <walker/controller/law_table.hpp>
#include <walker/controller/pss.hpp>
#include <walker/verification/oracle/paper_claims.hpp>

namespace walker::verify {
namespace {

using control::Claim;
using control::Supply;

double supplyOf(Supply s, const host::Ledger& l) {
  switch (s) {
    case Supply::W_c: return l.W_c;
    case Supply::W_rel: return l.W_rel;
    case Supply::none: return 0;
  }
  return 0;
}

// Ledger differences since the first sample (the ledger starts at zero, but a trial may
// start from a State that carries earlier integrals).
host::Ledger since(const sim::Sample& s0, const sim::Sample& s) {
  return host::difference(s0.ledger, s.ledger);
}

double maxAbs(std::initializer_list<double> xs) {
  double m = 0;
  for (double x : xs) m = std::max(m, std::abs(x));
  return m;
}

/// The law's dissipation rates recomputed from the recorded trajectory: a_f = u_bᵀK_F u_b
/// with u_b = [ω; v] of the base, a_j = eᵀK_j e, a_c = v_cᵀK_c v_c.
struct Rates {
  double a_f = 0, a_j = 0, a_c = 0;
};
Rates recomputeRates(const control::Gains& g, const sim::Sample& s) {
  Rates r;
  for (int i = 0; i < 3; ++i) {
    r.a_f += g.K_F[i] * s.trunk_omega[i] * s.trunk_omega[i] +
             g.K_F[3 + i] * s.trunk_vel[i] * s.trunk_vel[i];
    r.a_c += g.K_c[i] * s.com_vel[i] * s.com_vel[i];
  }
  for (std::size_t k = 0; k < s.q.size(); ++k) {
    const double e = s.q_des[k] - s.q[k];
    r.a_j += g.K_j[static_cast<Eigen::Index>(k)] * e * e;
  }
  return r;
}

/// A balance's estimate over one output interval (fixed steps with step doubling): its
/// change by the 2h - h differences summed with their signs, as its residual sums the
/// local errors of those intervals.
template <typename Balance>
double estimate(const sim::Sample& s, const Balance& balance) {
  return std::abs(balance(sim::stepErrorSample(s)));
}

void note(CheckResult& c, const std::string& what) {
  if (!c.pass && c.detail.empty()) c.detail = what;
}

std::string at(double t) {
  char buf[48];
  std::snprintf(buf, sizeof buf, " at t = %.4g s", t);
  return buf;
}

/// Check 13, plausibility: every criterion a violation against its own tolerance, the
/// detail naming the first that failed, what and when.
CheckResult plausibility(const std::vector<sim::Sample>& samples, const PlausibilityLimits& L) {
  CheckResult c;
  c.gating = true;
  if (!L.known) {
    c.detail = "not run: no plausibility limits were given (sim::plausibilityLimits)";
    return c;
  }
  const double big = *std::max_element(L.foot_radius.begin(), L.foot_radius.end());
  std::string first;
  auto add = [&](double violation, double tol, double t, const std::string& what) {
    const bool was = c.pass;
    c.add(violation, tol, t);
    if (was && !c.pass && first.empty()) first = what + at(t);
  };
  const std::size_t nf = L.feet.size();
  std::vector<std::array<double, 2>> touchdown(nf, {std::nan(""), std::nan("")});
  double low_start = std::numeric_limits<double>::quiet_NaN();
  char buf[200];
  for (const sim::Sample& s : samples) {
    // A body's origin more than the largest foot radius below the ground.
    for (std::size_t b = 0; b < L.bodies.size() && 7 * b + 2 < s.body_pose.size(); ++b) {
      const double depth = L.ground_height - s.body_pose[7 * b + 2];
      std::snprintf(buf, sizeof buf, "body %s %.3g m below the ground", L.bodies[b].c_str(), depth);
      add(depth, big, s.t, buf);
    }
    // A body that carries no foot resting on the ground (whole-body contact).
    for (std::size_t b = 0; b < L.bodies.size() && b < s.body_ground_force.size(); ++b) {
      if (!(s.weight > 0)) break;
      const double share = s.body_ground_force[b] / s.weight;
      std::snprintf(buf, sizeof buf, "body %s on the ground, carrying %.3g %% of the weight",
                    L.bodies[b].c_str(), 100 * share);
      add(share, L.body_touch, s.t, buf);
    }
    // A foot's centre below the ground: sunk past its radius.
    for (std::size_t i = 0; i < nf && 3 * i + 2 < s.foot_centre.size(); ++i) {
      const double sunk = L.ground_height + L.foot_radius[i] - s.foot_centre[3 * i + 2];
      std::snprintf(buf, sizeof buf, "foot %s sunk %.3g m into the ground", L.feet[i].c_str(), sunk);
      add(sunk, L.foot_radius[i], s.t, buf);
    }
    // A joint past its limit by more than the tolerance.
    for (std::size_t k = 0; k < L.joints.size() && k < s.q.size(); ++k) {
      const double past = std::max(L.lower[k] - s.q[k], s.q[k] - L.upper[k]);
      if (!std::isfinite(past)) continue;  // a continuous joint has no limit
      std::snprintf(buf, sizeof buf, "joint %s at %.3g, past its limit [%.3g, %.3g] by %.3g",
                    L.joints[k].c_str(), s.q[k], L.lower[k], L.upper[k], past);
      add(past, L.limit_tolerance, s.t, buf);
    }
    // The base below a fraction of its standing height for longer than a fall.
    const double h = s.trunk_pos[2] - L.ground_height;
    if (h < L.low_fraction * L.standing_height) {
      if (std::isnan(low_start)) low_start = s.t;
      std::snprintf(buf, sizeof buf, "the base at %.3g m, below %.0f %% of its standing height %.3g m for %.3g s",
                    h, 100 * L.low_fraction, L.standing_height, s.t - low_start);
      add(s.t - low_start, L.low_time, s.t, buf);
    } else {
      low_start = std::numeric_limits<double>::quiet_NaN();
    }
    // A foot sliding within one stance phase (it carries load from its touch-down on).
    for (std::size_t i = 0; i < nf && 3 * i + 2 < s.foot_force.size(); ++i) {
      const double x = s.foot_centre[3 * i], y = s.foot_centre[3 * i + 1];
      if (!(s.foot_force[3 * i + 2] > 0)) {
        touchdown[i] = {std::nan(""), std::nan("")};
        continue;
      }
      if (std::isnan(touchdown[i][0])) touchdown[i] = {x, y};
      const double slid = std::hypot(x - touchdown[i][0], y - touchdown[i][1]);
      std::snprintf(buf, sizeof buf, "foot %s slid %.3g m in one stance phase", L.feet[i].c_str(), slid);
      add(slid, L.slide, s.t, buf);
    }
  }
  if (!c.pass) c.detail = "implausible: " + first;
  return c;
}

// =========================================================================================
// The checks, one function each (docs/theory.md section 5); their rows are kChecks below.

std::string worstAt(const CheckResult& r) {
  std::ostringstream os;
  os << "worst " << r.worst << " against tolerance " << r.tol << " at t = " << r.t_worst << " s";
  return os.str();
}

/// The detail of a failed check: `what`, then where it was worst (unless it said already).
CheckResult& noted(CheckResult& r, const std::string& what) {
  note(r, what + worstAt(r));
  return r;
}

/// 1. Physics balance: KE + PE_g - W_act - W_c - W_stop - W_body constant.  Its error is the sum of
/// its terms' errors, each of order accuracy × the term's magnitude.
CheckResult checkPhysics(const CheckContext& x, const TrialChecks&) {
  CheckResult r;
  const double E0 = x.samples.front().physicsEnergy();
  for (std::size_t i = 0; i < x.samples.size(); ++i) {
    const sim::Sample& s = x.samples[i];
    const double E = s.physicsEnergy();
    const host::Ledger d = x.since(i);
    const double scale =
        maxAbs({E, s.kinetic_energy, s.potential_gravity, d.W_act, d.W_c, d.W_stop, d.W_body});
    r.add(std::abs(E - E0),
          x.doubling ? x.toleranceWith(x.step_error_physics[i], scale) : x.tolerance(scale, i),
          s.t);
  }
  return noted(r, "energy balance drifted: ");
}

/// 4. Closure of the law's balance, with the judging claim's terms.
CheckResult checkClosure(const CheckContext& x, const TrialChecks&) {
  CheckResult r;
  if (x.claim.kind == Claim::Kind::none) return r;
  const sim::Sample& s0 = x.samples.front();
  for (std::size_t i = 0; i < x.samples.size(); ++i) {
    const sim::Sample& s = x.samples[i];
    r.add(std::abs(closureResidual(x.claim, s0, s)), x.tolerance(closureScale(x.claim, s0, s), i),
          s.t);
  }
  return noted(r, "the law's balance did not close: ");
}

/// The declaration against the paper's claim (once per trial); a registered law has none.
CheckResult checkClaims(const CheckContext& x, const TrialChecks&) {
  CheckResult r;
  if (!x.entry.builtin) {
    r.detail = "not applicable: " + x.entry.name +
               " is not a law of the paper (its claim is declared by the user, not the paper's)";
    return r;
  }
  const std::vector<std::string> differ = claimDifferences(x.law.id, x.law.claim);
  r.add(differ.empty() ? 0.0 : 1.0, 0.5, x.samples.front().t);
  if (!differ.empty()) {
    std::string d = "declared claim differs from the paper's: ";
    for (std::size_t i = 0; i < differ.size(); ++i) d += (i ? "; " : "") + differ[i];
    r.detail = d;
  }
  return r;
}

/// The host's measurement against the dense one.
CheckResult checkMeasurement(const CheckContext& x, const TrialChecks&) {
  CheckResult r;
  for (const sim::Sample& s : x.samples)
    r.add(s.measure_error, x.opt.rounding * std::max(1.0, s.measure_scale), s.t);
  return noted(r, "host measurement differs from the dense one: ");
}

/// The replayed torque against the law's equation, before and after the actuator limits.
/// It needs an independent reference: the verification's own for a built-in law, the one
/// given at registration for a registered law.
CheckResult checkReplay(const CheckContext& x, const TrialChecks&) {
  CheckResult r;
  if (!(x.entry.builtin || static_cast<bool>(x.entry.reference))) {
    r.detail = "not run: " + x.entry.name +
               " was registered without a reference function, so nothing independent says "
               "what torque it should have commanded";
    return r;
  }
  int replayed = 0;
  for (const sim::Sample& s : x.samples)
    if (s.replayed) {
      ++replayed;
      r.add(std::max(s.replay_error, s.replay_applied_error), x.opt.rounding * s.replay_scale, s.t);
    }
  // A sampled run whose output samples never coincide with a control sample could not be
  // replayed: that is a failure of the check, not a pass.
  if (x.opt.mode == host::Mode::sampled && replayed == 0) {
    r.add(std::numeric_limits<double>::infinity(), 1.0, x.samples.front().t);
    r.detail = "no output sample was a control sample: nothing could be replayed (choose an "
               "output interval that is a multiple of the control period)";
  }
  return noted(r, "applied torque differs from the law's equation: ");
}

/// The PSS identity q̇ᵀτ_pss = σ_applied where the form is active, and the budget.
CheckResult checkPss(const CheckContext& x, const TrialChecks&) {
  CheckResult r;
  if (x.claim.kind == Claim::Kind::none || !x.law.has_pss) return r;
  const control::PssParams& p = x.opt.law.pss;
  for (const sim::Sample& s : x.samples) {
    const std::vector<double>& qd = s.qdot;
    double qtau = 0, tau_max = 0, mag = std::abs(s.sigma_applied);
    for (std::size_t k = 0; k < qd.size(); ++k) {
      qtau += qd[k] * s.tau_pss[k];
      mag += std::abs(qd[k] * s.tau_pss[k]);
      tau_max = std::max(tau_max, std::abs(s.tau_pss[k]));
    }
    const double tol = x.opt.rounding * std::max(mag, 1e-12);
    const Eigen::Map<const Eigen::VectorXd> qdot(qd.data(), static_cast<Eigen::Index>(qd.size()));
    r.add(control::pssActive(p, qdot) ? std::abs(qtau - s.sigma_applied) : 0.0, tol, s.t);
    if (p.budget > 0) r.add(tau_max - p.budget, x.opt.rounding * p.budget, s.t);
  }
  return noted(r, "PSS identity q̇ᵀτ_pss = σ or its budget broken: ");
}

/// Π by cause: the parts sum to Π; none accrues where its cause is absent.
CheckResult checkPiCauses(const CheckContext& x, const TrialChecks&) {
  CheckResult r;
  if (x.claim.kind == Claim::Kind::none || !x.law.has_pss) return r;
  const bool sampled = x.opt.mode == host::Mode::sampled;
  for (std::size_t i = 0; i < x.samples.size(); ++i) {
    const double t = x.samples[i].t;
    const host::Ledger d = x.since(i);
    const double parts = d.Pi_eps + d.Pi_budget + d.Pi_hold;
    const double tol = x.tolerance(maxAbs({d.Pi, d.Pi_eps, d.Pi_budget, d.Pi_hold}), i);
    r.add(std::abs(d.Pi - parts), tol, t);
    r.add(std::abs(d.Pi_eps_active), tol, t);
    r.add(std::abs(d.Pi_budget_unclamped), tol, t);
    if (!sampled && !x.opt.torque_limits) r.add(std::abs(d.Pi_hold), tol, t);
  }
  return noted(r, "a part of Π accrued without its cause: ");
}

/// The law's rates recomputed from the trajectory, and Q_excess's integrand.
CheckResult checkRates(const CheckContext& x, const TrialChecks&) {
  CheckResult r;
  const Claim& c = x.claim;
  if (c.kind == Claim::Kind::none) return r;
  const control::LawParams& p = x.opt.law;
  const bool rates_apply = c.A_f || c.A_j || c.A_c;
  for (const sim::Sample& s : x.samples) {
    if (rates_apply) {
      // Both what the law reports and what the host integrates into the ledger there.
      const Rates want = recomputeRates(p.gains, s);
      auto one = [&](bool used, double law_rate, double ledger_rate, double w) {
        if (!used) return;
        const double tol = x.opt.rounding * std::max(w, 1e-12);
        r.add(std::abs(law_rate - w), tol, s.t);
        r.add(std::abs(ledger_rate - w), tol, s.t);
      };
      one(c.A_f, s.a_f, s.ledger_rate.A_f, want.a_f);
      one(c.A_j, s.a_j, s.ledger_rate.A_j, want.a_j);
      one(c.A_c, s.a_c, s.ledger_rate.A_c, want.a_c);
    }
    // Q_excess's integrand, max(0, Q̇ - s), against Q̇ assembled here from the actuator and
    // contact powers the ledger integrates, gravity's power from the recorded CoM velocity
    // and the spring's from the recorded errors (for (36), ½κ̇ eᵀK_P,nom e = U' + p_s), and s
    // the paper's literal supply rate (not the law's declaration of it).
    const Eigen::VectorXd& K_P = p.gains.K_P;
    double ed_K_e = 0, mag = 0;
    const std::size_t n = std::min({s.q.size(), s.q_des.size(), s.qdot.size(), s.qdot_des.size()});
    for (std::size_t k = 0; k < n; ++k) {
      const double e = s.q_des[k] - s.q[k], ed = s.qdot_des[k] - s.qdot[k];
      ed_K_e += ed * K_P[static_cast<Eigen::Index>(k)] * e;
    }
    const host::Ledger& rate = s.ledger_rate;
    const double gravity_power = s.weight * s.com_vel[2];
    double supply = 0;
    if (x.passivity())
      supply = supplyOf(c.literal_supply, rate) - (c.literal_minus_W_rot ? rate.W_rot : 0);
    const double terms[] = {rate.W_act, rate.W_c, rate.W_stop, rate.W_body, gravity_power,
                            s.kappa_used * ed_K_e, s.U_rate, s.p_s, rate.W_rel, rate.W_rot};
    for (double v : terms) mag = std::max(mag, std::abs(v));
    const double Qdot = rate.W_act + rate.W_c + rate.W_ext() - gravity_power +
                        s.kappa_used * ed_K_e + s.U_rate + s.p_s;
    r.add(std::abs(std::max(0.0, Qdot - supply) - rate.Q_excess),
          x.opt.rounding * std::max(mag, 1e-12), s.t);
  }
  return noted(r, "a_f/a_j/a_c or Q_excess's integrand differ from their formulas: ");
}

/// Law (36): the κ that scales K_P stays in [κ_min, 1], and nothing κ could have paid is
/// left unpaid.  (The integrated state may overshoot κ_min by the integrator's error where
/// κ̇ stops there; the law reads it clamped, and the ledger counts that exactly.)
CheckResult checkLaw36(const CheckContext& x, const TrialChecks&) {
  CheckResult r;
  if (x.claim.kind == Claim::Kind::none || !x.entry.state.kappa) return r;
  const control::LawParams& p = x.opt.law;
  for (std::size_t i = 0; i < x.samples.size(); ++i) {
    const sim::Sample& s = x.samples[i];
    const host::Ledger d = x.since(i);
    r.add(std::max(p.law36.kappa_min - s.kappa_used, s.kappa_used - 1.0), x.opt.rounding, s.t);
    r.add(d.U_plus_unexcused, x.tolerance(maxAbs({d.U_plus, d.U}), i), s.t);
  }
  return noted(r, "κ out of range or withheld dissipation left unpaid: ");
}

CheckResult checkPlausible(const CheckContext& x, const TrialChecks&) {
  return plausibility(x.samples, x.opt.plausibility);
}

/// 2 and 3, literally: Q̇ ≤ s at every instant (s the supply of section 4.2 in the full
/// floating base, 0 for V̇ ≤ 0), every excess integrated in the State (Q_excess), so that
/// no excess is netted out by dissipation before or after it.  Its tolerance: the
/// integration error of Q_excess itself, against its magnitude and Q's.
CheckResult literalClaim(const CheckContext& x, Claim::Kind kind) {
  CheckResult r;
  if (x.claim.kind != kind) return r;
  const sim::Sample& s0 = x.samples.front();
  for (std::size_t i = 0; i < x.samples.size(); ++i) {
    const sim::Sample& s = x.samples[i];
    const host::Ledger d = x.since(i);
    const double scale = maxAbs({s.storage(), s0.storage(), d.Q_excess});
    r.add(d.Q_excess,
          x.doubling ? x.toleranceWith(x.step_error_excess[i], scale) : x.tolerance(scale, i), s.t);
  }
  return r;
}
CheckResult checkPassivityLiteral(const CheckContext& x, const TrialChecks&) {
  return literalClaim(x, Claim::Kind::passivity);
}
CheckResult checkLyapunovLiteral(const CheckContext& x, const TrialChecks&) {
  return literalClaim(x, Claim::Kind::lyapunov);
}

/// Accounted passivity: ΔQ ≤ supply + Π (implied by closure).
CheckResult checkPassivityAccounted(const CheckContext& x, const TrialChecks&) {
  CheckResult r;
  if (!x.passivity()) return r;
  const sim::Sample& s0 = x.samples.front();
  for (std::size_t i = 0; i < x.samples.size(); ++i) {
    const sim::Sample& s = x.samples[i];
    const host::Ledger d = x.since(i);
    const double acc = supplyOf(x.claim.closure_supply, d) + d.Pi + d.W_ext();
    r.add(s.storage() - s0.storage() - acc, x.tolerance(closureScale(x.claim, s0, s), i), s.t);
  }
  return r;
}

/// Accounted Lyapunov: V - Π - [W_rot] - [U⁺] non-increasing between consecutive samples.
CheckResult checkLyapunovAccounted(const CheckContext& x, const TrialChecks&) {
  CheckResult r;
  if (!x.lyapunov()) return r;
  const Claim& c = x.claim;
  auto W = [&](const sim::Sample& s, const host::Ledger& l) {
    return s.storage() - l.Pi - l.W_ext() - (c.W_rot ? l.W_rot : 0) - (c.U ? l.U_plus : 0);
  };
  for (std::size_t i = 1; i < x.samples.size(); ++i) {
    const sim::Sample& s = x.samples[i];
    const sim::Sample& prev = x.samples[i - 1];
    const host::Ledger d = x.since(i), dp = x.since(i - 1);
    const double scale = maxAbs({s.storage(), prev.storage(), d.Pi, d.W_rot, d.U_plus, d.W_ext()});
    // Between consecutive samples: the estimate of this output interval alone.
    r.add(W(s, d) - W(prev, dp),
          x.doubling ? x.toleranceWith(
                           estimate(s, [&](const sim::Sample& v) { return W(v, v.ledger); }), scale)
                     : x.tolerance(scale, i),
          s.t);
  }
  return r;
}

/// 5. GAS (stability claims only): the verdict of the analysis runChecks made
/// (TrialChecks::gas): converged, or why not.
CheckResult checkGas(const CheckContext& x, const TrialChecks& so_far) {
  CheckResult r;
  const GasResult& g = so_far.gas;
  if (!g.ran) return r;
  r.ran = true;
  r.pass = g.converged;
  r.margin = g.converged ? 1.0 : -1.0;
  r.worst = g.e_inf_end;
  r.tol = x.opt.e_tol;
  r.t_worst = x.samples.back().t;
  if (!g.converged) r.detail = g.cause;
  return r;
}

/// An experiment's expectation against its trial's checks: passes iff the claim came out
/// as expected.  Margin: for "holds", the literal check's (or (bound - deficit)/bound with
/// a bound) or ±1 for GAS; for "fails", minus that.
CheckResult checkExpectation(const CheckContext& x, const TrialChecks& c) {
  CheckResult r;
  if (!x.opt.expected) return r;
  const CheckOptions::Expected& e = *x.opt.expected;
  r.ran = true;
  r.t_worst = x.samples.back().t;
  double holds_margin = 0;  // >= 0 iff the claim held
  if (e.gas) {
    holds_margin = c.gas.converged ? 1.0 : -1.0;
    r.worst = c.gas.e_inf_end;
  } else {
    const CheckResult& lit = c.passivity_literal.ran ? c.passivity_literal : c.lyapunov_literal;
    r.worst = c.literal_deficit;
    if (!std::isnan(e.deficit_at_most)) {
      holds_margin = (e.deficit_at_most - c.literal_deficit) / e.deficit_at_most;
      r.tol = e.deficit_at_most;
    } else {
      holds_margin = lit.margin;
      r.tol = lit.tol;
    }
  }
  r.margin = e.holds ? holds_margin : -holds_margin;
  if (std::isnan(r.margin)) r.margin = -std::numeric_limits<double>::infinity();
  r.pass = r.margin >= 0;
  if (!r.pass)
    r.detail = std::string("expected ") + (e.gas ? "GAS" : "the literal claim") +
               (e.holds ? " to hold" : " to fail") + " in experiment " + e.experiment + " (" +
               e.isolates + "); it " + (e.holds ? "failed" : "held");
  return r;
}

/// The literal deficit over the trial and from the settling time on (a finding beside the
/// literal checks, read by the expectation).
void literalDeficit(const CheckContext& x, TrialChecks& out) {
  double deficit = 0, at_settle = std::numeric_limits<double>::quiet_NaN(), settled = 0;
  for (std::size_t i = 0; i < x.samples.size(); ++i) {
    const double t = x.samples[i].t, excess = x.since(i).Q_excess;
    deficit = std::max(deficit, excess);
    // The value at the first sample at or after the settling time, and the largest deficit
    // since then.
    if (!(t >= x.opt.settle)) continue;
    if (std::isnan(at_settle)) at_settle = excess;
    settled = std::max(settled, excess - at_settle);
  }
  out.literal_deficit = deficit;
  out.literal_deficit_settled = settled;
}

using Base = CheckGating::Base;
using Rule = ToleranceRule;

std::vector<CheckInfo>& registry() {
  static std::vector<CheckInfo> table(kChecks.begin(), kChecks.end());
  return table;
}

bool gated(const CheckGating& g, const CheckContext& x, bool literal_gates, bool gas_gates) {
  const bool base = g.base == Base::always ||
                    (g.base == Base::literal_expected && literal_gates) ||
                    (g.base == Base::gas_expected && gas_gates);
  return base && !(g.estimate_ungates && x.doubling) && !(g.ideal_claim && x.opt.realistic) &&
         !(g.law_as_written && x.opt.negative_control);
}

}  // namespace

// name, member, what it catches, gating {base, estimate ungates, ideal claim, law as written},
// tolerance rule, column {header, width}, function.
const std::array<CheckInfo, kBuiltinCheckCount> kChecks = {{
    {"physics", &TrialChecks::physics,
     "a simulator set-up that loses or invents energy: a force left out of W_act or W_c",
     {Base::always, true, false, false}, Rule::integration, {"physics"}, checkPhysics},
    {"closure", &TrialChecks::closure,
     "a law or ledger whose power balance does not close: a wrong σ, a dropped term, a ledger "
     "term left out",
     {Base::always, true, false, false}, Rule::integration, {"closure"}, checkClosure},
    {"claims", &TrialChecks::claims,
     "a law that declares a claim (supply, storage, closure terms, equation) other than the "
     "paper's",
     {Base::always, false, false, true}, Rule::criterion, {"claims"}, checkClaims},
    {"measurement", &TrialChecks::measurement,
     "a host that measures G, h, J_cᵀf_g, v_c or the contact forces wrongly (against calcM "
     "and dense Jacobians)",
     {Base::always, false, false, false}, Rule::rounding, {"meas"}, checkMeasurement},
    {"replay", &TrialChecks::replay,
     "a host that applies a torque other than the law's: a held torque never written, a law "
     "that is not its equation",
     {Base::always, false, false, true}, Rule::rounding, {"replay"}, checkReplay},
    {"pss", &TrialChecks::pss,
     "a PSS vector without q̇ᵀv = 1 where the PSS is active, a PSS switched off, a budget "
     "exceeded",
     {Base::always, false, false, true}, Rule::rounding, {"pss"}, checkPss},
    {"pi_causes", &TrialChecks::pi_causes,
     "a Π that no cause explains: ε loss while the PSS is active, budget loss within the "
     "budget, hold loss in continuous mode, parts that do not sum to Π",
     {Base::always, true, false, true}, Rule::integration, {"pi-cause"}, checkPiCauses},
    {"rates", &TrialChecks::rates,
     "a wrong a_f, a_j or a_c formula, or a ledger that integrates something else (a_f, a_j, "
     "a_c, Q_excess's max(0, Q̇ - s))",
     {Base::always, false, false, true}, Rule::rounding, {"rates"}, checkRates},
    // κ's range has a rounding tolerance, U⁺'s the integration one (which decides the policy).
    {"law36", &TrialChecks::law36,
     "(36)'s κ leaving [κ_min, 1], or withheld dissipation that κ could have paid and did not",
     {Base::always, true, false, true}, Rule::integration, {"law36"}, checkLaw36},
    {"plausible", &TrialChecks::plausible,
     "a robot that is not physically plausible: a body through the floor, a foot sunk past its "
     "centre, a joint past its limit, the base collapsed, a foot sliding in stance",
     {Base::always, false, false, false}, Rule::criterion, {"plausib"}, checkPlausible},
    {"passivity_literal", &TrialChecks::passivity_literal,
     "the paper's passivity claim as stated (a finding: Π and W_rot explain a failure)",
     {Base::literal_expected, false, true, false}, Rule::integration, {"literal", 9},
     checkPassivityLiteral},
    {"passivity_accounted", &TrialChecks::passivity_accounted,
     "the claim with Π joining the supply; implied by closure",
     {Base::always, true, true, true}, Rule::integration, {"accounted", 9},
     checkPassivityAccounted},
    {"lyapunov_literal", &TrialChecks::lyapunov_literal,
     "the paper's V non-increasing as stated (a finding: Π, W_rot and U+ explain a failure)",
     {Base::literal_expected, false, true, false}, Rule::integration, {"literal", 9},
     checkLyapunovLiteral},
    {"lyapunov_accounted", &TrialChecks::lyapunov_accounted,
     "V - Π - W_rot - U+ non-increasing; implied by closure",
     {Base::always, true, true, true}, Rule::integration, {"accounted", 9},
     checkLyapunovAccounted},
    {"gas", &TrialChecks::gas_verdict,
     "the stability claims (8), (10), (15), (27), (36) observed: does the motion die out, and "
     "is the rest the desired equilibrium? A finding unless the suite's `expect` gates it",
     {Base::gas_expected, false, true, false}, Rule::criterion, {"GAS", 6}, checkGas},
    {"expectation", &TrialChecks::expectation,
     "an experiment whose claim did not come out as it must (a control that no longer fails, "
     "a fix that no longer holds)",
     {Base::always, false, false, false}, Rule::criterion, {}, checkExpectation},
}};

void CheckResult::add(double violation, double tolerance, double t) {
  ran = true;
  const double m = (tolerance - violation) / tolerance;
  if (!(m >= margin)) {  // also catches NaN: a NaN violation is the worst of all
    margin = std::isnan(m) ? -std::numeric_limits<double>::infinity() : m;
    worst = violation;
    tol = tolerance;
    t_worst = t;
  }
  pass = margin >= 0;
}

const std::vector<CheckInfo>& checkTable() { return registry(); }

const CheckInfo& checkInfo(CheckId id) {
  const std::vector<CheckInfo>& t = checkTable();
  WALKER_DEMAND(index(id) < t.size(), "check id " + std::to_string(index(id)) + " of " +
                                          std::to_string(t.size()));
  return t[index(id)];
}

std::optional<CheckId> findCheckId(const std::string& name) {
  const std::vector<CheckInfo>& t = checkTable();
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i].name == name) return static_cast<CheckId>(i);
  return std::nullopt;
}

CheckId registerCheck(CheckInfo info) {
  auto refuse = [&](const std::string& why) {
    throw std::invalid_argument("registerCheck '" + info.name + "': " + why);
  };
  if (info.name.empty()) refuse("a check needs a name");
  if (findCheckId(info.name)) refuse("a check of that name exists");
  if (!info.run) refuse("a check needs a function");
  if (info.member) refuse("a registered check's result is kept by id, not in a member");
  if (info.gating.estimate_ungates && info.tolerance != ToleranceRule::integration)
    refuse("only a check with the integration tolerance rule is ungated by its estimate");
  registry().push_back(std::move(info));
  return static_cast<CheckId>(registry().size() - 1);
}

const CheckResult& TrialChecks::at(CheckId id) const {
  const CheckInfo& k = checkInfo(id);
  if (k.member) return this->*k.member;
  static const CheckResult kNotRun;
  const std::size_t i = index(id) - kBuiltinCheckCount;
  return i < registered.size() ? registered[i] : kNotRun;
}

CheckResult& TrialChecks::at(CheckId id) {
  const CheckInfo& k = checkInfo(id);
  if (k.member) return this->*k.member;
  const std::size_t i = index(id) - kBuiltinCheckCount;
  if (i >= registered.size()) registered.resize(i + 1);
  return registered[i];
}

void ungateEnergyChecks(TrialChecks& c) {
  for (std::size_t i = 0; i < checkTable().size(); ++i)
    if (checkTable()[i].gating.estimate_ungates) c.at(static_cast<CheckId>(i)).gating = false;
}

bool TrialChecks::gatingPassed() const {
  for (std::size_t i = 0; i < checkTable().size(); ++i) {
    const CheckResult& r = at(static_cast<CheckId>(i));
    if (r.ran && r.gating && !r.pass) return false;
  }
  return true;
}

CheckResult& RowChecks::operator[](CheckId id) {
  WALKER_DEMAND(index(id) < checkTable().size(), "a row's check id beyond the check table");
  if (by_id_.size() <= index(id)) by_id_.resize(index(id) + 1);
  if (!by_id_[index(id)]) by_id_[index(id)].emplace();
  return *by_id_[index(id)];
}

const CheckResult* RowChecks::find(CheckId id) const {
  return index(id) < by_id_.size() && by_id_[index(id)] ? &*by_id_[index(id)] : nullptr;
}

bool RowChecks::empty() const {
  for (const auto& c : by_id_)
    if (c) return false;
  return true;
}

std::vector<CheckId> RowChecks::ids() const {
  std::vector<CheckId> out;
  for (std::size_t i = 0; i < by_id_.size(); ++i)
    if (by_id_[i]) out.push_back(static_cast<CheckId>(i));
  return out;
}

std::string registeredLawNote(control::LawId id) {
  const control::LawEntry& e = control::lawEntry(id);
  if (e.builtin) return "";
  return "Law " + e.name + " is " + e.origin + " (control::registerLaw), not a law of "
         "the paper: closure and its literal and accounted claims are judged with the claim "
         "declared by the user, not the paper's (" + std::string(e.info.claim.literal) +
         "); the claims check is not applicable (not a law of the paper); " +
         (e.reference ? "the replay runs against the reference function it was registered with."
                      : "the replay check does not run: it was registered without a reference "
                        "function.");
}

double closureResidual(const Claim& c, const sim::Sample& s0, const sim::Sample& s) {
  const host::Ledger d = since(s0, s);
  // The joints' stops and the bodies' ground contact are the robot's, outside every law's
  // balance: external supplies (W_ext).
  double r = s.storage() - s0.storage() + d.D_j - supplyOf(c.closure_supply, d) - d.Pi - d.W_ext();
  if (c.A_f) r += d.A_f;
  if (c.A_j) r += d.A_j;
  if (c.A_c) r += d.A_c;
  if (c.W_rot) r -= d.W_rot;
  if (c.U) r -= d.U;
  return r;
}

double closureScale(const Claim& c, const sim::Sample& s0, const sim::Sample& s) {
  const host::Ledger d = since(s0, s);
  return maxAbs({s.storage(), s0.storage(), d.D_j, supplyOf(c.closure_supply, d), d.Pi, d.W_ext(),
                 c.A_f ? d.A_f : 0, c.A_j ? d.A_j : 0, c.A_c ? d.A_c : 0,
                 c.W_rot ? d.W_rot : 0, c.U ? d.U : 0});
}

double CheckContext::tolerance(double scale, std::size_t i) const {
  if (doubling) return toleranceWith(step_error_closure[i], scale);
  return opt.factor * opt.accuracy * std::max(opt.energy_scale, scale);
}

double CheckContext::toleranceWith(double estimate, double scale) const {
  return estimate + opt.rounding * std::max(opt.energy_scale, scale);
}

host::Ledger CheckContext::since(std::size_t i) const {
  return verify::since(samples.front(), samples[i]);
}

TrialChecks runChecks(const control::LawInfo& law, const std::vector<sim::Sample>& samples,
                      const CheckOptions& opt, bool literal_gates, bool gas_gates) {
  if (samples.size() < 2) throw std::invalid_argument("runChecks: fewer than two samples");
  if (law.claim.kind != Claim::Kind::none &&
      opt.law.gains.K_P.size() != static_cast<Eigen::Index>(samples.front().q.size()))
    throw std::invalid_argument(
        "runChecks: CheckOptions::law has K_P for " + std::to_string(opt.law.gains.K_P.size()) +
        " joints, the samples " + std::to_string(samples.front().q.size()) +
        ": set it to the law as it ran (the host's options().law), whose gains the checks "
        "recompute the rates and the spring's power with");
  // A built-in law is judged by the paper's claim, not by its own declaration; a registered
  // law has no claim in the paper, and is judged by the one it declares.
  const control::LawEntry& entry = control::lawEntry(law.id);
  CheckContext x{law, entry, entry.builtin ? paperClaim(law.id) : law.claim, samples, opt, false,
                 {}, {}, {}};
  // Fixed steps with step doubling (rk-merson-fixed): a balance's tolerance is the run's
  // own estimate of its integration error up to the sample, Σ over the output intervals of
  // |the balance's change by the (2h result - h result) of their hold intervals|, plus
  // rounding.  Physics and closure have their own; the Lyapunov checks, which compare
  // consecutive samples, the estimate of their own balance over the last output interval;
  // the other balance checks that of closure.  The estimate is not a bound (it falls short
  // where a foot touches down inside a hold interval), so these checks are reported and do
  // not gate (docs/theory.md section 5.3); the suites refuse fixed steps altogether.
  x.doubling = samples.front().has_step_error;
  if (x.doubling) {
    const sim::Sample zero;
    double physics = 0, closure = 0, excess = 0;
    for (const sim::Sample& s : samples) {
      if (!s.has_step_error)
        throw std::invalid_argument("runChecks: sample at t = " + std::to_string(s.t) +
                                    " has no step-doubling error estimate, the first has");
      physics += estimate(s, [](const sim::Sample& v) { return v.physicsEnergy(); });
      closure += estimate(s, [&](const sim::Sample& v) { return closureResidual(x.claim, zero, v); });
      excess += estimate(s, [](const sim::Sample& v) { return v.ledger.Q_excess; });
      x.step_error_physics.push_back(physics);
      x.step_error_closure.push_back(closure);
      x.step_error_excess.push_back(excess);
    }
  }
  TrialChecks out;
  out.claim_source = entry.builtin ? "paper" : "user";
  for (const sim::Sample& s : samples) {
    const host::Ledger d = since(samples.front(), s);
    out.peak_energy = std::max({out.peak_energy, std::abs(s.kinetic_energy), std::abs(d.Pi),
                                std::abs(d.W_rot), std::abs(d.W_act), std::abs(d.W_c)});
  }
  out.blew_up = out.peak_energy > opt.blow_up_factor * opt.robot_energy;
  if (x.passivity() || x.lyapunov()) literalDeficit(x, out);
  // The stability analysis (stability claims only), whose verdict is check `gas`.
  if (x.lyapunov()) {
    GasOptions go;
    go.e_tol = opt.e_tol;
    go.u_tol = opt.u_tol;
    go.tracking = law.tracking;
    go.robot_energy = opt.robot_energy;
    go.W_rot_applies = x.claim.W_rot;
    out.gas = analyseGas(samples, go);
  }
  // Every check of the table, in its order (GAS and the expectation read the ones before),
  // then its row's gating policy.
  const std::vector<CheckInfo>& table = checkTable();
  for (std::size_t i = 0; i < table.size(); ++i) {
    CheckResult& r = out.at(static_cast<CheckId>(i));
    r = table[i].run(x, out);
    r.gating = gated(table[i].gating, x, literal_gates, gas_gates);
  }
  if (out.gas.ran) out.gas.gating = out.gas_verdict.gating;
  return out;
}

}  // namespace walker::verify
