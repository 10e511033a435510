#include "verification/checks.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <stdexcept>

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
  const host::Ledger& a = s0.ledger;
  host::Ledger d = s.ledger;
  d.W_act -= a.W_act, d.W_c -= a.W_c, d.W_rel -= a.W_rel, d.W_rot -= a.W_rot;
  d.D_j -= a.D_j, d.Pi -= a.Pi, d.Pi_eps -= a.Pi_eps, d.Pi_budget -= a.Pi_budget;
  d.Pi_hold -= a.Pi_hold, d.Pi_flight -= a.Pi_flight;
  d.A_f -= a.A_f, d.A_j -= a.A_j, d.A_c -= a.A_c, d.U -= a.U, d.U_plus -= a.U_plus;
  return d;
}

double maxAbs(std::initializer_list<double> xs) {
  double m = 0;
  for (double x : xs) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace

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

bool TrialChecks::gatingPassed() const {
  for (const CheckResult* c : {&physics, &closure, &passivity_literal, &passivity_accounted,
                               &lyapunov_literal, &lyapunov_accounted})
    if (c->ran && c->gating && !c->pass) return false;
  return !(gas.ran && gas.gating && !gas.converged);
}

double closureResidual(const Claim& c, const sim::Sample& s0, const sim::Sample& s) {
  const host::Ledger d = since(s0, s);
  double r = s.storage() - s0.storage() + d.D_j - supplyOf(c.closure_supply, d) - d.Pi;
  if (c.A_f) r += d.A_f;
  if (c.A_j) r += d.A_j;
  if (c.A_c) r += d.A_c;
  if (c.W_rot) r -= d.W_rot;
  if (c.U) r -= d.U;
  return r;
}

double closureScale(const Claim& c, const sim::Sample& s0, const sim::Sample& s) {
  const host::Ledger d = since(s0, s);
  return maxAbs({s.storage(), s0.storage(), d.D_j, supplyOf(c.closure_supply, d), d.Pi,
                 c.A_f ? d.A_f : 0, c.A_j ? d.A_j : 0, c.A_c ? d.A_c : 0,
                 c.W_rot ? d.W_rot : 0, c.U ? d.U : 0});
}

TrialChecks runChecks(const control::LawInfo& law, const std::vector<sim::Sample>& samples,
                      const CheckOptions& opt, bool literal_gates, bool gas_gates) {
  if (samples.size() < 2) throw std::invalid_argument("runChecks: fewer than two samples");
  const Claim& c = law.claim;
  auto tolerance = [&](double scale) {
    return opt.factor * opt.accuracy * std::max(opt.energy_scale, scale);
  };
  TrialChecks out;
  out.physics.gating = true;
  const sim::Sample& s0 = samples.front();
  const double E0 = s0.physicsEnergy();
  const bool passivity = c.kind == Claim::Kind::passivity;
  const bool lyapunov = c.kind == Claim::Kind::lyapunov;
  out.closure.gating = out.passivity_accounted.gating = out.lyapunov_accounted.gating = true;
  out.passivity_literal.gating = out.lyapunov_literal.gating = literal_gates;

  double deficit = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    const sim::Sample& s = samples[i];
    // 1. Physics balance: KE + PE_g - W_act - W_c constant.  Its error is the sum of
    // its terms' errors, each of order accuracy × the term's magnitude.
    const double E = s.physicsEnergy();
    const host::Ledger d_phys = since(s0, s);
    const double scale_phys = maxAbs({E, s.kinetic_energy, s.potential_gravity, d_phys.W_act,
                                      d_phys.W_c});
    out.physics.add(std::abs(E - E0), tolerance(scale_phys), s.t);
    if (c.kind == Claim::Kind::none) continue;
    // 4. Closure of the law's own balance.
    const double scale = closureScale(c, s0, s);
    out.closure.add(std::abs(closureResidual(c, s0, s)), tolerance(scale), s.t);
    const host::Ledger d = since(s0, s);
    const double dQ = s.storage() - s0.storage();
    if (passivity) {
      // 2. ΔQ ≤ literal supply (- W_rot in the full floating base); accounted: + Π.
      const double lit = supplyOf(c.literal_supply, d) - (c.literal_minus_W_rot ? d.W_rot : 0);
      const double acc = supplyOf(c.closure_supply, d) + d.Pi;
      const double v_lit = dQ - lit;
      out.passivity_literal.add(v_lit, tolerance(std::max(scale, std::abs(d.W_rot))), s.t);
      out.passivity_accounted.add(dQ - acc, tolerance(scale), s.t);
      deficit = std::max(deficit, v_lit);
    }
    if (lyapunov && i > 0) {
      // 3. V non-increasing between consecutive samples; accounted: V - Π - [W_rot] - [U⁺].
      const sim::Sample& p = samples[i - 1];
      const host::Ledger dp = since(s0, p);
      const double dV = s.storage() - p.storage();
      out.lyapunov_literal.add(dV, tolerance(maxAbs({s.storage(), p.storage()})), s.t);
      auto W = [&](const sim::Sample& x, const host::Ledger& l) {
        return x.storage() - l.Pi - (c.W_rot ? l.W_rot : 0) - (c.U ? l.U_plus : 0);
      };
      const double scale_acc = maxAbs({s.storage(), p.storage(), d.Pi, d.W_rot, d.U_plus});
      out.lyapunov_accounted.add(W(s, d) - W(p, dp), tolerance(scale_acc), s.t);
      deficit += std::max(0.0, dV);
    }
  }
  out.literal_deficit = passivity ? std::max(0.0, deficit) : deficit;

  // 5. GAS: reach the bound and stay there until the end.
  if (law.has_pss) {
    out.gas.ran = true;
    out.gas.gating = gas_gates;
    auto inside = [&](const sim::Sample& s) {
      return s.e_inf < opt.e_tol && (law.tracking || s.u_norm < opt.u_tol);
    };
    size_t first = samples.size();
    while (first > 0 && inside(samples[first - 1])) --first;
    out.gas.converged = first < samples.size();
    if (out.gas.converged) out.gas.time = samples[first].t;
  }
  return out;
}

}  // namespace walker::verify
