#include <walker/verification/checks.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <sstream>
#include <stdexcept>

#include <walker/controller/law_table.hpp>
#include <walker/verification/paper_claims.hpp>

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

double norm2(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v * v;
  return s;
}

/// The PSS form's activity rule on the joint rates the law saw (docs/theory.md section 3).
bool pssActive(const control::PssParams& p, const std::vector<double>& qdot) {
  switch (p.form) {
    case control::PssForm::paper:
      for (double v : qdot)
        if (std::abs(v) > p.eps) return true;
      return false;
    case control::PssForm::min_norm: return norm2(qdot) > p.eps * p.eps;
    case control::PssForm::regularized: return norm2(qdot) >= p.eps * p.eps;
  }
  return false;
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

}  // namespace

const std::array<CheckInfo, 14> kChecks = {{
    {"physics", &TrialChecks::physics,
     "a simulator set-up that loses or invents energy: a force left out of W_act or W_c"},
    {"closure", &TrialChecks::closure,
     "a law or ledger whose power balance does not close: a wrong σ, a dropped term, a ledger "
     "term left out"},
    {"claims", &TrialChecks::claims,
     "a law that declares a claim (supply, storage, closure terms, equation) other than the "
     "paper's"},
    {"measurement", &TrialChecks::measurement,
     "a host that measures G, h, J_cᵀf_g, v_c or the contact forces wrongly (against calcM "
     "and dense Jacobians)"},
    {"replay", &TrialChecks::replay,
     "a host that applies a torque other than the law's: a held torque never written, a law "
     "that is not its equation"},
    {"pss", &TrialChecks::pss,
     "a PSS vector without q̇ᵀv = 1 where the PSS is active, a PSS switched off, a budget "
     "exceeded"},
    {"pi_causes", &TrialChecks::pi_causes,
     "a Π that no cause explains: ε loss while the PSS is active, budget loss within the "
     "budget, hold loss in continuous mode, parts that do not sum to Π"},
    {"rates", &TrialChecks::rates,
     "a wrong a_f, a_j or a_c formula, or a ledger that integrates something else (a_f, a_j, "
     "a_c, Q_excess's max(0, Q̇ - s))"},
    {"law36", &TrialChecks::law36,
     "(36)'s κ leaving [κ_min, 1], or withheld dissipation that κ could have paid and did not"},
    {"plausible", &TrialChecks::plausible,
     "a robot that is not physically plausible: a body through the floor, a foot sunk past its "
     "centre, a joint past its limit, the base collapsed, a foot sliding in stance"},
    {"passivity_literal", &TrialChecks::passivity_literal,
     "the paper's passivity claim as stated (a finding: Π and W_rot explain a failure)"},
    {"passivity_accounted", &TrialChecks::passivity_accounted,
     "the claim with Π joining the supply; implied by closure"},
    {"lyapunov_literal", &TrialChecks::lyapunov_literal,
     "the paper's V non-increasing as stated (a finding: Π, W_rot and U+ explain a failure)"},
    {"lyapunov_accounted", &TrialChecks::lyapunov_accounted,
     "V - Π - W_rot - U+ non-increasing; implied by closure"},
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

void ungateEnergyChecks(TrialChecks& c) {
  for (CheckResult* r : {&c.physics, &c.closure, &c.pi_causes, &c.law36,
                         &c.passivity_accounted, &c.lyapunov_accounted})
    r->gating = false;
}

bool TrialChecks::gatingPassed() const {
  for (const CheckInfo& c : kChecks) {
    const CheckResult& r = this->*c.member;
    if (r.ran && r.gating && !r.pass) return false;
  }
  return !(gas.ran && gas.gating && !gas.converged);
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
  const Claim& c = entry.builtin ? paperClaim(law.id) : law.claim;
  // Fixed steps with step doubling (rk-merson-fixed): a balance's tolerance is the run's
  // own estimate of its integration error up to the sample, Σ over the output intervals of
  // |the balance's change by the (2h result - h result) of their hold intervals|, plus
  // rounding.  Physics and closure have their own; the Lyapunov checks, which compare
  // consecutive samples, the estimate of their own balance over the last output interval;
  // the other balance checks that of closure.  The estimate is not a bound (it falls short
  // where a foot touches down inside a hold interval), so these checks are reported and do
  // not gate (docs/theory.md section 5.3); the suites refuse fixed steps altogether.
  const bool doubling = samples.front().has_step_error;
  double step_error_physics = 0, step_error_closure = 0, step_error_excess = 0;
  const sim::Sample zero;
  // A balance's estimate over one output interval: its changes by the 2h - h differences
  // summed with their signs, as its residual sums the local errors of those intervals.
  auto estimate = [&](const sim::Sample& s, const auto& balance) {
    return std::abs(balance(sim::stepErrorSample(s)));
  };
  auto tolerance = [&](double scale) {
    if (doubling) return step_error_closure + opt.rounding * std::max(opt.energy_scale, scale);
    return opt.factor * opt.accuracy * std::max(opt.energy_scale, scale);
  };
  TrialChecks out;
  const sim::Sample& s0 = samples.front();
  const double E0 = s0.physicsEnergy();
  const bool passivity = c.kind == Claim::Kind::passivity;
  const bool lyapunov = c.kind == Claim::Kind::lyapunov;
  for (const CheckInfo& k : kChecks) (out.*k.member).gating = true;
  out.passivity_literal.gating = out.lyapunov_literal.gating = literal_gates;

  // The declaration against the paper's claim (once per trial); a registered law has none.
  out.claim_source = entry.builtin ? "paper" : "user";
  if (entry.builtin) {
    const std::vector<std::string> differ = claimDifferences(law.id, law.claim);
    out.claims.add(differ.empty() ? 0.0 : 1.0, 0.5, s0.t);
    if (!differ.empty()) {
      std::string d = "declared claim differs from the paper's: ";
      for (std::size_t i = 0; i < differ.size(); ++i) d += (i ? "; " : "") + differ[i];
      out.claims.detail = d;
    }
  } else {
    out.claims.detail = "not applicable: " + entry.name +
                        " is not a law of the paper (its claim is declared by the user, not "
                        "the paper's)";
  }
  // The replay needs an independent reference: the verification's own for a built-in law,
  // the one given at registration for a registered law.
  const bool replayable = entry.builtin || static_cast<bool>(entry.reference);
  if (!replayable)
    out.replay.detail = "not run: " + entry.name +
                        " was registered without a reference function, so nothing independent "
                        "says what torque it should have commanded";

  const control::LawParams& p = opt.law;
  const bool is36 = entry.state.kappa;  // (36)'s κ: the law36 check
  const bool rates_apply = c.A_f || c.A_j || c.A_c;
  const bool sampled = opt.mode == host::Mode::sampled;
  int replayed = 0;
  double deficit = 0;
  // The literal value at the first sample at or after the settling time, and the largest
  // deficit since then.
  double at_settle = std::numeric_limits<double>::quiet_NaN(), settled = 0;
  auto fromSettle = [&](double t, double value) {
    if (!(t >= opt.settle)) return;
    if (std::isnan(at_settle)) at_settle = value;
    settled = std::max(settled, value - at_settle);
  };
  for (size_t i = 0; i < samples.size(); ++i) {
    const sim::Sample& s = samples[i];
    // 1. Physics balance: KE + PE_g - W_act - W_c - W_stop - W_body constant.  Its error is the sum of
    // its terms' errors, each of order accuracy × the term's magnitude.
    const double E = s.physicsEnergy();
    const host::Ledger d = since(s0, s);
    if (doubling) {
      if (!s.has_step_error)
        throw std::invalid_argument("runChecks: sample at t = " + std::to_string(s.t) +
                                    " has no step-doubling error estimate, the first has");
      step_error_physics += estimate(s, [](const sim::Sample& x) { return x.physicsEnergy(); });
      step_error_closure +=
          estimate(s, [&](const sim::Sample& x) { return closureResidual(c, zero, x); });
    }
    const double physics_scale =
        maxAbs({E, s.kinetic_energy, s.potential_gravity, d.W_act, d.W_c, d.W_stop, d.W_body});
    out.physics.add(std::abs(E - E0),
                    doubling ? step_error_physics +
                                   opt.rounding * std::max(opt.energy_scale, physics_scale)
                             : tolerance(physics_scale),
                    s.t);
    out.peak_energy = std::max({out.peak_energy, std::abs(s.kinetic_energy), std::abs(d.Pi),
                                std::abs(d.W_rot), std::abs(d.W_act), std::abs(d.W_c)});

    // The host's measurement against the dense one; the replayed torque against the
    // law's equation, before and after the actuator limits.
    out.measurement.add(s.measure_error, opt.rounding * std::max(1.0, s.measure_scale), s.t);
    if (replayable && s.replayed) {
      ++replayed;
      const double r = std::max(s.replay_error, s.replay_applied_error);
      out.replay.add(r, opt.rounding * s.replay_scale, s.t);
    }
    if (c.kind == Claim::Kind::none) continue;

    // The PSS identity q̇ᵀτ_pss = σ_applied where the form is active, and the budget.
    if (law.has_pss) {
      const std::vector<double>& qd = s.qdot;
      double qtau = 0, tau_max = 0, mag = std::abs(s.sigma_applied);
      for (std::size_t k = 0; k < qd.size(); ++k) {
        qtau += qd[k] * s.tau_pss[k];
        mag += std::abs(qd[k] * s.tau_pss[k]);
        tau_max = std::max(tau_max, std::abs(s.tau_pss[k]));
      }
      const double tol = opt.rounding * std::max(mag, 1e-12);
      out.pss.add(pssActive(p.pss, qd) ? std::abs(qtau - s.sigma_applied) : 0.0, tol, s.t);
      if (p.pss.budget > 0) out.pss.add(tau_max - p.pss.budget, opt.rounding * p.pss.budget, s.t);
    }

    // 4. Closure of the law's balance, with the paper's terms.
    const double scale = closureScale(c, s0, s);
    out.closure.add(std::abs(closureResidual(c, s0, s)), tolerance(scale), s.t);

    // Π by cause: the parts sum to Π; none accrues where its cause is absent.
    if (law.has_pss) {
      const double parts = d.Pi_eps + d.Pi_budget + d.Pi_hold;
      const double tol = tolerance(maxAbs({d.Pi, d.Pi_eps, d.Pi_budget, d.Pi_hold}));
      out.pi_causes.add(std::abs(d.Pi - parts), tol, s.t);
      out.pi_causes.add(std::abs(d.Pi_eps_active), tol, s.t);
      out.pi_causes.add(std::abs(d.Pi_budget_unclamped), tol, s.t);
      if (!sampled && !opt.torque_limits) out.pi_causes.add(std::abs(d.Pi_hold), tol, s.t);
    }

    // The law's rates, recomputed from the trajectory.
    if (rates_apply) {
      // Both what the law reports and what the host integrates into the ledger there.
      const Rates r = recomputeRates(p.gains, s);
      auto one = [&](bool used, double law_rate, double ledger_rate, double want) {
        if (!used) return;
        const double tol = opt.rounding * std::max(want, 1e-12);
        out.rates.add(std::abs(law_rate - want), tol, s.t);
        out.rates.add(std::abs(ledger_rate - want), tol, s.t);
      };
      one(c.A_f, s.a_f, s.ledger_rate.A_f, r.a_f);
      one(c.A_j, s.a_j, s.ledger_rate.A_j, r.a_j);
      one(c.A_c, s.a_c, s.ledger_rate.A_c, r.a_c);
    }

    // Q_excess's integrand, max(0, Q̇ - s), against Q̇ assembled here from the actuator and
    // contact powers the ledger integrates, gravity's power from the recorded CoM velocity
    // and the spring's from the recorded errors (for (36), ½κ̇ eᵀK_P,nom e = U' + p_s), and s
    // the paper's literal supply rate (not the law's declaration of it).
    {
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
      if (passivity)
        supply = supplyOf(c.literal_supply, rate) - (c.literal_minus_W_rot ? rate.W_rot : 0);
      const double terms[] = {rate.W_act, rate.W_c, rate.W_stop, rate.W_body, gravity_power,
                              s.kappa_used * ed_K_e, s.U_rate, s.p_s, rate.W_rel, rate.W_rot};
      for (double x : terms) mag = std::max(mag, std::abs(x));
      const double Qdot = rate.W_act + rate.W_c + rate.W_ext() - gravity_power +
                          s.kappa_used * ed_K_e + s.U_rate + s.p_s;
      out.rates.add(std::abs(std::max(0.0, Qdot - supply) - rate.Q_excess),
                    opt.rounding * std::max(mag, 1e-12), s.t);
    }

    // Law (36): the κ that scales K_P stays in [κ_min, 1], and nothing κ could have paid is
    // left unpaid.  (The integrated state may overshoot κ_min by the integrator's error
    // where κ̇ stops there; the law reads it clamped, and the ledger counts that exactly.)
    if (is36) {
      out.law36.add(std::max(p.law36.kappa_min - s.kappa_used, s.kappa_used - 1.0),
                    opt.rounding, s.t);
      out.law36.add(d.U_plus_unexcused, tolerance(maxAbs({d.U_plus, d.U})), s.t);
    }

    // 2 and 3, literally: Q̇ ≤ s at every instant (s the supply of section 4.2 in the full
    // floating base, 0 for V̇ ≤ 0), every excess integrated in the State (Q_excess), so that
    // no excess is netted out by dissipation before or after it.  Its tolerance: the
    // integration error of Q_excess itself, against its magnitude and Q's.
    const double dQ = s.storage() - s0.storage();
    if (passivity || lyapunov) {
      if (doubling)
        step_error_excess += estimate(s, [](const sim::Sample& x) { return x.ledger.Q_excess; });
      const double scale_x = maxAbs({s.storage(), s0.storage(), d.Q_excess});
      CheckResult& literal = passivity ? out.passivity_literal : out.lyapunov_literal;
      literal.add(d.Q_excess,
                  doubling ? step_error_excess + opt.rounding * std::max(opt.energy_scale, scale_x)
                           : tolerance(scale_x),
                  s.t);
      deficit = std::max(deficit, d.Q_excess);
      fromSettle(s.t, d.Q_excess);
    }
    if (passivity) {
      // Accounted: ΔQ ≤ supply + Π (implied by closure).
      const double acc = supplyOf(c.closure_supply, d) + d.Pi + d.W_ext();
      out.passivity_accounted.add(dQ - acc, tolerance(scale), s.t);
    }
    if (lyapunov && i > 0) {
      // Accounted: V - Π - [W_rot] - [U⁺] non-increasing between consecutive samples.
      const sim::Sample& prev = samples[i - 1];
      const host::Ledger dp = since(s0, prev);
      auto W = [&](const sim::Sample& x, const host::Ledger& l) {
        return x.storage() - l.Pi - l.W_ext() - (c.W_rot ? l.W_rot : 0) - (c.U ? l.U_plus : 0);
      };
      const double scale_acc =
          maxAbs({s.storage(), prev.storage(), d.Pi, d.W_rot, d.U_plus, d.W_ext()});
      // Between consecutive samples: the estimate of this output interval alone.
      auto between = [&](double est, double scale) {
        return doubling ? est + opt.rounding * std::max(opt.energy_scale, scale)
                        : tolerance(scale);
      };
      out.lyapunov_accounted.add(
          W(s, d) - W(prev, dp),
          between(estimate(s, [&](const sim::Sample& x) { return W(x, x.ledger); }), scale_acc),
          s.t);
    }
  }
  out.literal_deficit = deficit;
  out.literal_deficit_settled = settled;

  out.blew_up = out.peak_energy > opt.blow_up_factor * opt.robot_energy;

  // A sampled run whose output samples never coincide with a control sample could not be
  // replayed: that is a failure of the check, not a pass.
  if (replayable && sampled && replayed == 0) {
    out.replay.add(std::numeric_limits<double>::infinity(), 1.0, s0.t);
    out.replay.detail = "no output sample was a control sample: nothing could be replayed "
                        "(choose an output interval that is a multiple of the control period)";
  }
  auto at = [](const CheckResult& r) {
    std::ostringstream os;
    os << "worst " << r.worst << " against tolerance " << r.tol << " at t = " << r.t_worst << " s";
    return os.str();
  };
  if (doubling) ungateEnergyChecks(out);  // an estimate, not a bound: reported, never gating
  note(out.physics, "energy balance drifted: " + at(out.physics));
  note(out.closure, "the law's balance did not close: " + at(out.closure));
  note(out.measurement, "host measurement differs from the dense one: " + at(out.measurement));
  note(out.replay, "applied torque differs from the law's equation: " + at(out.replay));
  note(out.pss, "PSS identity q̇ᵀτ_pss = σ or its budget broken: " + at(out.pss));
  note(out.pi_causes, "a part of Π accrued without its cause: " + at(out.pi_causes));
  note(out.rates, "a_f/a_j/a_c or Q_excess's integrand differ from their formulas: " + at(out.rates));
  note(out.law36, "κ out of range or withheld dissipation left unpaid: " + at(out.law36));

  out.plausible = plausibility(samples, opt.plausibility);

  // 5. GAS (stability claims only): converged, or why not.
  if (lyapunov) {
    GasOptions go;
    go.e_tol = opt.e_tol;
    go.u_tol = opt.u_tol;
    go.tracking = law.tracking;
    go.robot_energy = opt.robot_energy;
    go.W_rot_applies = c.W_rot;
    out.gas = analyseGas(samples, go);
    out.gas.gating = gas_gates;
  }
  return out;
}

}  // namespace walker::verify
