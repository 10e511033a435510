#include <walker/verification/checks/checks.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <sstream>
#include <stdexcept>

#include <walker/controller/law_table.hpp>
#include <walker/controller/pss.hpp>
#include <walker/core/demand.hpp>
#include <walker/verification/checks/checks_internal.hpp>
#include <walker/verification/oracle/paper_claims.hpp>

namespace walker::verify {

using detail::at;
using detail::estimate;
using detail::maxAbs;
using detail::supplyOf;

namespace {

using control::Claim;
using control::Supply;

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

void note(CheckResult& c, const std::string& what) {
  if (!c.pass && c.detail.empty()) c.detail = what;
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

}  // namespace

// =========================================================================================
// The checks, one function each (docs/theory.md section 5); their rows are kChecks
// (check_table.cpp).

namespace {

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

}  // namespace

/// 1. Physics balance: KE + PE_g - W_act - W_c - W_stop - W_body constant.  Its error is the sum of
/// its terms' errors, each of order accuracy × the term's magnitude.
CheckResult detail::checkPhysics(const CheckContext& x, const TrialChecks&) {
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
CheckResult detail::checkClosure(const CheckContext& x, const TrialChecks&) {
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
CheckResult detail::checkClaims(const CheckContext& x, const TrialChecks&) {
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
CheckResult detail::checkMeasurement(const CheckContext& x, const TrialChecks&) {
  CheckResult r;
  for (const sim::Sample& s : x.samples)
    r.add(s.measure_error, x.opt.rounding * std::max(1.0, s.measure_scale), s.t);
  return noted(r, "host measurement differs from the dense one: ");
}

/// The replayed torque against the law's equation, before and after the actuator limits.
/// It needs an independent reference: the verification's own for a built-in law, the one
/// given at registration for a registered law.
CheckResult detail::checkReplay(const CheckContext& x, const TrialChecks&) {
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
CheckResult detail::checkPss(const CheckContext& x, const TrialChecks&) {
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
CheckResult detail::checkPiCauses(const CheckContext& x, const TrialChecks&) {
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
CheckResult detail::checkRates(const CheckContext& x, const TrialChecks&) {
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
CheckResult detail::checkLaw36(const CheckContext& x, const TrialChecks&) {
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

CheckResult detail::checkPlausible(const CheckContext& x, const TrialChecks&) {
  return plausibility(x.samples, x.opt.plausibility);
}

namespace {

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

}  // namespace

CheckResult detail::checkPassivityLiteral(const CheckContext& x, const TrialChecks&) {
  return literalClaim(x, Claim::Kind::passivity);
}

CheckResult detail::checkLyapunovLiteral(const CheckContext& x, const TrialChecks&) {
  return literalClaim(x, Claim::Kind::lyapunov);
}

/// Accounted passivity: ΔQ ≤ supply + Π (implied by closure).
CheckResult detail::checkPassivityAccounted(const CheckContext& x, const TrialChecks&) {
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
CheckResult detail::checkLyapunovAccounted(const CheckContext& x, const TrialChecks&) {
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
CheckResult detail::checkGas(const CheckContext& x, const TrialChecks& so_far) {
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
CheckResult detail::checkExpectation(const CheckContext& x, const TrialChecks& c) {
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

}  // namespace walker::verify
