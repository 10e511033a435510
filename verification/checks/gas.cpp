#include <walker/verification/checks/gas.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <walker/core/least_squares.hpp>
#include <walker/core/ledger.hpp>

namespace walker::verify {

namespace {

std::string words(const char* format, double a, double b = 0, double c = 0) {
  char buf[200];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

}  // namespace

GasResult analyseGas(const std::vector<sim::Sample>& s, const GasOptions& opt) {
  if (s.size() < 2) throw std::invalid_argument("analyseGas: fewer than two samples");
  GasResult g;
  g.ran = true;
  const sim::Sample& last = s.back();
  const double T0 = s.front().t, T = last.t;
  g.e_inf_end = last.e_inf;

  // Convergence: inside the bounds from some sample to the end.
  auto inside = [&](const sim::Sample& x) {
    return x.e_inf < opt.e_tol && (opt.tracking || x.u_norm < opt.u_tol);
  };
  std::size_t first = s.size();
  while (first > 0 && inside(s[first - 1])) --first;
  g.converged = first < s.size();
  if (g.converged) g.time = s[first].t;

  // The final window: at least two samples.
  const double t_w = T - opt.window * (T - T0);
  std::size_t w0 = s.size() - 2;
  while (w0 > 0 && s[w0 - 1].t >= t_w) --w0;
  const double span = T - s[w0].t;
  double ke = 0, z_min = s[w0].trunk_pos[2], z_max = z_min, z_mean = 0;
  bool airborne = false;
  for (std::size_t i = w0; i < s.size(); ++i) {
    ke = std::max(ke, s[i].kinetic_energy);
    z_min = std::min(z_min, s[i].trunk_pos[2]);
    z_max = std::max(z_max, s[i].trunk_pos[2]);
    z_mean += s[i].trunk_pos[2];
    airborne = airborne || s[i].feet_in_contact == 0;
  }
  z_mean /= static_cast<double>(s.size() - w0);
  g.final_ke = ke;
  g.final_vdot = span > 0 ? (last.storage() - s[w0].storage()) / span : 0;
  g.W_rot_rate = span > 0 ? (last.ledger.W_rot - s[w0].ledger.W_rot) / span : 0;
  const double rest_ke = opt.rest_fraction * opt.robot_energy;
  g.at_rest = ke < rest_ke && std::abs(g.final_vdot) * span < rest_ke;

  // A limit cycle: not at rest, and the trunk height oscillating about its mean.
  int crossings = 0;
  for (std::size_t i = w0 + 1; i < s.size(); ++i)
    crossings += (s[i - 1].trunk_pos[2] - z_mean) * (s[i].trunk_pos[2] - z_mean) < 0;
  g.cycle_amplitude = 0.5 * (z_max - z_min);
  if (!g.at_rest && crossings >= 4 && g.cycle_amplitude > 1e-5) {
    g.limit_cycle = true;
    g.cycle_frequency = crossings / (2.0 * span);
  }

  // V's decay rate, where V - V(T) is still above 5 % of its fall.
  const double V0 = s.front().storage(), VT = last.storage();
  if (V0 > VT) {
    std::vector<double> t, lnv;
    for (const auto& x : s) {
      const double d = x.storage() - VT;
      if (d < 0.05 * (V0 - VT)) break;
      t.push_back(x.t);
      lnv.push_back(std::log(d));
    }
    if (t.size() >= 3) g.decay_rate = -leastSquaresSlope(t, lnv);
  }

  if (g.converged) return g;
  // Why not.  First the state the motion ended in.
  bool flight = false, touched = false;
  for (const auto& x : s) {
    flight = flight || (touched && x.feet_in_contact == 0);
    touched = touched || x.feet_in_contact > 0;
  }
  GasCause kind = GasCause::none;
  std::string state;
  if (airborne) {
    kind = GasCause::flight;
    state = "the walker hops: no foot on the ground in the final window";
  } else if (g.limit_cycle) {
    kind = GasCause::limit_cycle;
    state = words("a limit cycle: trunk height %.3g mm amplitude at %.3g Hz, KE up to %.3g J",
                  1e3 * g.cycle_amplitude, g.cycle_frequency, ke);
  } else if (g.at_rest && last.e_inf >= opt.e_tol) {
    kind = GasCause::offset_at_rest;
    state = words("an offset at rest: |e|inf = %.3g rad (bound %.3g), the legs' load held by "
                  "K_P e away from the set point", last.e_inf, opt.e_tol);
  } else if (g.at_rest) {
    kind = GasCause::joints_chatter;
    state = words("joints chatter at rest: KE %.3g J but |u| = %.3g (bound %.3g)", ke,
                  last.u_norm, opt.u_tol);
  } else if (VT > V0) {
    kind = GasCause::energy_grows;
    state = words("energy grows: V(T)/V(0) = %.3g, KE %.3g J at the end", VT / V0, ke);
  } else {
    kind = GasCause::still_moving;
    state = words("still moving at the end: KE %.3g J, V falling at %.3g W", ke, -g.final_vdot);
  }
  // Then what fed energy in over the trial, among the terms of the law's balance: the
  // largest, if it exceeds the rest threshold and the motion did not die out.
  const double T_all = T - T0;
  const host::Ledger d = host::difference(s.front().ledger, last.ledger);
  struct Source { GasCause kind; const char* what; double joules; };
  const Source sources[] = {
      {GasCause::pumped_by_W_rot, "W_rot (the base-rotation residual)", opt.W_rot_applies ? d.W_rot : 0},
      {GasCause::pumped_by_Pi_hold, "\xCE\xA0_hold (the zero-order hold)", d.Pi_hold},
      {GasCause::pumped_by_Pi_eps, "\xCE\xA0_eps (the PSS below \xCE\xB5)", d.Pi_eps}};
  const Source* top = nullptr;
  for (const Source& src : sources)
    if (src.joules > rest_ke && (!top || src.joules > top->joules)) top = &src;
  if (top && !g.at_rest) {
    g.cause_kind = top->kind;
    char buf[160];
    std::snprintf(buf, sizeof buf, "energy pumped in through %s: %.3g J in %.3g s (%.3g W); ",
                  top->what, top->joules, T_all, top->joules / std::max(T_all, 1e-9));
    g.cause = buf + state;
  } else {
    g.cause_kind = kind;
    g.cause = state;
  }
  if (flight && kind != GasCause::flight) g.cause += " (it was airborne earlier)";
  return g;
}

}  // namespace walker::verify
