#include <walker/verification/report/run_analysis.hpp>

#include <algorithm>
#include <cmath>

namespace walker::verify {

std::vector<FootStance> stanceContacts(const std::vector<sim::Sample>& samples,
                                       const control::CrawlGait& gait, double load_threshold) {
  const control::GaitParams& p = gait.params();
  const double swing = (1 - p.duty_factor) * p.period;
  const double t_end = samples.empty() ? 0 : samples.back().t;
  std::vector<FootStance> out;
  for (int leg = 0; leg < gait.legCount(); ++leg) {
    FootStance f;
    f.leg = gait.legName(leg);
    auto loaded = [&](const sim::Sample& s) {
      return s.foot_force.at(3 * leg + 2) > load_threshold;
    };
    double touchdowns = 0, fraction = 0;
    // Touch-downs of the schedule: lift-off + swing, for every cycle from the ramp's end.
    const double first_liftoff = p.ramp + gait.liftOffPhase(leg) * p.period;
    for (double liftoff = first_liftoff; liftoff + swing < t_end; liftoff += p.period) {
      const double start = liftoff + swing, end = liftoff + p.period;  // cut by the samples
      int in_phase = 0, loaded_in_phase = 0, landed = 0;
      for (std::size_t k = 0; k < samples.size(); ++k) {
        const sim::Sample& s = samples[k];
        if (s.t >= start && s.t < end) {
          ++in_phase;
          loaded_in_phase += loaded(s);
        }
        if (k > 0 && s.t >= start - 0.5 * swing && s.t < end && loaded(s) &&
            !loaded(samples[k - 1]))
          ++landed;
      }
      if (in_phase == 0) continue;
      ++f.phases;
      touchdowns += landed;
      fraction += static_cast<double>(loaded_in_phase) / in_phase;
    }
    if (f.phases > 0) {
      f.touchdowns_per_phase = touchdowns / f.phases;
      f.loaded_fraction = fraction / f.phases;
    }
    out.push_back(f);
  }
  return out;
}

namespace {

WalkingAnalysis analyseWalking(const std::vector<sim::Sample>& samples, double t_end,
                               const WalkingOptions& o) {
  WalkingAnalysis w;
  const sim::Sample& first = samples.front();
  const sim::Sample& last = samples.back();
  // Tracking per leg: RMS of q_d - q over its three joints, after the fade-in.
  for (const control::GaitLeg& leg : o.geometry.legs) {
    double sum = 0;
    int count = 0;
    for (const auto& s : samples)
      if (s.t >= o.params.ramp)
        for (int k : leg.joints) {
          sum += std::pow(s.q_des[k] - s.q[k], 2);
          ++count;
        }
    w.tracking_rms.push_back(std::sqrt(sum / std::max(count, 1)));
  }
  w.lowest_trunk = 1e9;
  for (const auto& s : samples) {
    for (std::size_t k = 0; k < s.tau.size(); ++k) {
      if (std::abs(s.tau[k]) > w.peak_tau) w.peak_tau = std::abs(s.tau[k]), w.peak_joint = int(k);
      w.peak_tau_pss = std::max(w.peak_tau_pss, std::abs(s.tau_pss[k]));
    }
    w.max_tilt = std::max({w.max_tilt, std::abs(s.trunk_rpy[0]), std::abs(s.trunk_rpy[1])});
    w.lowest_trunk = std::min(w.lowest_trunk, s.trunk_pos[2]);
  }
  w.dx = last.com[0] - first.com[0];
  w.dy = last.com[1] - first.com[1];
  w.speed = w.dx / std::max(t_end, 1e-9);
  w.stance = stanceContacts(samples, control::CrawlGait(o.geometry, o.params), o.load_threshold);
  return w;
}

}  // namespace

RunAnalysis analyseRun(const std::vector<sim::Sample>& samples, double duration, double t_end,
                       const std::optional<WalkingOptions>& walking) {
  RunAnalysis a;
  const sim::Sample& first = samples.front();
  const sim::Sample& last = samples.back();
  a.z_start = first.trunk_pos[2];
  a.z_end = last.trunk_pos[2];
  double z_min = 1e9, z_max = -1e9;
  for (const auto& s : samples)
    if (s.t >= 0.5 * duration)
      z_min = std::min(z_min, s.trunk_pos[2]), z_max = std::max(z_max, s.trunk_pos[2]);
  a.z_range_late = z_max - z_min;
  a.roll_end = last.trunk_rpy[0];
  a.pitch_end = last.trunk_rpy[1];
  for (std::size_t i = 0; 3 * i + 2 < last.foot_force.size(); ++i) {
    a.foot_fz_end.push_back(last.foot_force[3 * i + 2]);
    a.fz_end += last.foot_force[3 * i + 2];
  }
  a.feet_in_contact_end = last.feet_in_contact;
  a.contact_books = (last.ledger.W_c - first.ledger.W_c) +
                    (last.ledger.W_body - first.ledger.W_body) +
                    (last.potential_contact - first.potential_contact) +
                    (last.dissipated_contact - first.dissipated_contact);
  if (walking) a.walking = analyseWalking(samples, t_end, *walking);
  return a;
}

}  // namespace walker::verify
