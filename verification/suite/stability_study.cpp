#include <walker/verification/suite/stability_study.hpp>

#include <stdexcept>

#include <algorithm>
#include <cmath>
#include <limits>

#include <walker/core/constants.hpp>
#include <walker/core/least_squares.hpp>
#include <walker/verification/simulation/simulation.hpp>

namespace walker::verify {
namespace {


/// The equilibrium's host and State, built from a spec; `state` is at the equilibrium
/// when `result.converged`.
struct EquilibriumRun {
  sim::Simulation sim;
  SimTK::State state;
  EquilibriumResult result;
  EquilibriumRun(const model::Morphology& morph, const RunSetup& setup, const RunSpec& spec)
      : sim(morph, setup.host, setup.sim, setup.mechanics) {
    state = sim.initialState();
    sim.model().applyMechanics(state);
    EquilibriumOptions o;
    o.base_rotation = spec.mechanics != model::Mechanics::rotation_locked;
    result = solveEquilibrium(sim.host(), state, o);
  }
};

LinearizeOptions linearizeOptions(const RunSpec& spec) {
  LinearizeOptions o;
  o.base_rotation = spec.mechanics != model::Mechanics::rotation_locked;
  return o;
}

/// The largest offset of a sample's coordinates from the equilibrium's (joints, trunk
/// position and roll-pitch-yaw).
double displacement(const sim::Sample& s, const sim::Sample& eq) {
  double d = 0;
  for (std::size_t k = 0; k < s.q.size(); ++k) d = std::max(d, std::abs(s.q[k] - eq.q[k]));
  for (int a = 0; a < 3; ++a) {
    d = std::max(d, std::abs(s.trunk_pos[a] - eq.trunk_pos[a]));
    d = std::max(d, std::abs(std::remainder(s.trunk_rpy[a] - eq.trunk_rpy[a], 2 * kPi)));
  }
  return d;
}

}  // namespace

double StabilityPoint::maxGrowth() const { return linear ? linear->dominant().growth_rate : kNaN; }

StabilityPoint analyseStability(const model::Morphology& morph, const RunSpec& spec) {
  if (spec.mechanics == model::Mechanics::rigid_feet)
    throw std::invalid_argument(
        "mechanics 'rigid-feet': the linearization is over independent coordinates and "
        "does not handle the feet's constraints; use compliant, fixed-base or rotation-locked");
  const RunSpec eq = equilibriumSpec(spec);
  EquilibriumRun run(morph, equilibriumSetup(spec, morph.jointCount()), eq);
  StabilityPoint p;
  p.equilibrium = run.result;
  run.sim.model().system().realize(run.state, SimTK::Stage::Position);
  p.trunk_height = run.sim.model().base().getBodyOriginLocation(run.state)[2];
  if (run.result.converged) p.linear = linearize(run.sim.host(), run.state, linearizeOptions(eq));
  return p;
}

GrowthObservation observeGrowth(const model::Morphology& morph, const RunSpec& spec,
                                const StabilityPoint& point, double duration, double amplitude,
                                double linear_limit, double accuracy) {
  GrowthObservation g;
  if (!point.linear) {
    g.error = "no equilibrium, so no mode to watch";
    return g;
  }
  RunSpec eq = equilibriumSpec(spec);
  RunSetup setup = equilibriumSetup(spec, morph.jointCount());
  setup.sim.integrator = sim::IntegratorKind::cpodes;
  setup.sim.accuracy = accuracy;
  setup.sim.duration = duration;
  setup.sim.output_interval = std::min(1e-3, duration / 100);
  EquilibriumRun run(morph, setup, eq);
  if (!run.result.converged) {
    g.error = "the equilibrium was not found again: " + run.result.message;
    return g;
  }
  const LinearMode& m = point.linear->dominant();
  g.predicted = m.growth_rate;
  // The run starts from a State that only the pose is copied into: the solver's State has
  // been realized at many poses, and a contact tracker's history in it (a System with a
  // CompliantContactSubsystem) would leave that subsystem's force cache stale
  // (docs/simbody-notes.md).
  SimTK::State& start = run.sim.initialState();
  start.updQ() = run.state.getQ();
  start.updU() = 0;
  const sim::Sample at_eq = run.sim.sampleAt(SimTK::State(start));
  displace(run.sim.host(), *point.linear, m.direction, amplitude, start);
  const sim::RunResult r = run.sim.run([&](const sim::Sample& s) {
    g.t.push_back(s.t);
    g.d.push_back(displacement(s, at_eq));
  });
  g.ran = true;
  if (g.d.size() < 3) {
    g.error = "the run ended after " + std::to_string(g.d.size()) + " samples: " + r.stop_reason;
    return g;
  }
  // The envelope over one period of the mode (the displacement of an oscillation passes
  // near zero twice a period).
  const double period = m.frequency_hz > 0 ? 1.0 / m.frequency_hz : 0.0;
  std::vector<double> env(g.d.size());
  for (std::size_t i = 0, j0 = 0; i < g.d.size(); ++i) {
    while (g.t[i] - g.t[j0] > period) ++j0;
    env[i] = *std::max_element(g.d.begin() + j0, g.d.begin() + i + 1);
  }
  g.d_start = env.front();
  g.d_end = env.back();
  std::size_t a = 0, b = env.size();
  if (g.predicted > 0) {
    while (a < env.size() && env[a] < 10 * g.d_start) ++a;
  } else {
    while (a < env.size() && g.t[a] - g.t.front() < period) ++a;
  }
  for (std::size_t i = a; i < env.size(); ++i)
    if (env[i] > linear_limit || env[i] < 1e-4 * g.d_start) {
      b = i;
      break;
    }
  std::vector<double> t, y;
  for (std::size_t i = a; i < b; ++i)
    if (env[i] > 0) t.push_back(g.t[i]), y.push_back(std::log(env[i]));
  if (t.size() < 5) {
    g.error = "too few samples in the linear range to fit a rate";
    return g;
  }
  g.t_from = t.front();
  g.t_to = t.back();
  g.observed = leastSquaresSlope(t, y);
  return g;
}

std::vector<MapPoint> stabilityMap(const model::Morphology& morph, const RunSpec& spec,
                                   const std::vector<double>& kp, const std::vector<double>& kd) {
  std::vector<MapPoint> out;
  const int n = morph.jointCount();
  for (double p : kp)
    for (double d : kd) {
      RunSpec s = spec;
      control::Gains g = spec.gains ? *spec.gains : control::Gains::defaults(n);
      g.K_P.setConstant(p);
      g.K_D.setConstant(d);
      s.gains = g;
      const StabilityPoint sp = analyseStability(morph, s);
      MapPoint mp;
      mp.kp = p;
      mp.kd = d;
      const bool feet = spec.mechanics == model::Mechanics::fixed_base ||
                        sp.equilibrium.feet_loaded == morph.footCount();
      mp.equilibrium = sp.equilibrium.converged && feet;
      mp.growth = sp.maxGrowth();
      if (sp.linear) {
        mp.frequency_hz = sp.linear->dominant().frequency_hz;
        if (!sp.linear->dominant().shape.empty()) mp.mode = sp.linear->dominant().shape[0].first;
      }
      out.push_back(mp);
    }
  return out;
}

std::vector<double> logSpaced(double lo, double hi, int n) {
  std::vector<double> v;
  if (n <= 1) return {lo};
  for (int i = 0; i < n; ++i)
    v.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1)));
  return v;
}

}  // namespace walker::verify
