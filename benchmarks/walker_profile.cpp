// walker-profile: one hosted stance run with the integrator's statistics, for profiling
// (valgrind --tool=callgrind) and for comparing integrators at equal closure.
//
//   walker-profile [law=eq22] [integrator=cpodes] [accuracy=1e-6] [duration=0.5]
//                  [mode=continuous] [rate=1000] [legs=4] [torque_limits=0]
//                  [transition=<m/s>] [eps=1e-2] [interval=0.01] [reference=posture|sinusoids]
//                  [events=<Hz>] [fixed=<step s>] [budget=<N m>] [zweights=1|0]
//
// events=<Hz> adds a periodic event handler that changes nothing, to separate the cost of
// ending a step at every sample instant (and restarting the integrator there) from the
// cost of the held torque itself.  fixed=<h> integrates with the fixed step h (no error
// control); budget=<N m> caps the PSS torque (0.0001 takes the PSS out of the dynamics);
// zweights=0 takes every z (the ledger and κ) out of the integrator's error norm.
// It mirrors sim::Simulation::run (TimeStepper, stepTo at every output interval, the same
// perturbed stance start as walker-bench) but adds a counting Force to the System, so
// that the force evaluations (Dynamics realizations) per step are counted exactly,
// without touching the host.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <map>
#include <string>

#include <walker/benchmarks/bench_support.hpp>

using namespace walker;

namespace {

// A Force that applies nothing and counts how often the System evaluates forces.
class CountingForce : public SimTK::Force::Custom::Implementation {
 public:
  explicit CountingForce(long* counter) : counter_(counter) {}
  void calcForce(const SimTK::State&, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    ++*counter_;
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  long* counter_;
};

// A periodic event that changes nothing.
class NoOpEvent : public SimTK::PeriodicEventHandler {
 public:
  explicit NoOpEvent(double interval) : SimTK::PeriodicEventHandler(interval) {}
  void handleEvent(SimTK::State&, SimTK::Real, bool&) const override {}
};

std::unique_ptr<SimTK::Integrator> makeIntegrator(const SimTK::System& sys, const std::string& k) {
  if (k == "cpodes")
    return std::make_unique<SimTK::CPodesIntegrator>(sys, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
  if (k == "rk-merson") return std::make_unique<SimTK::RungeKuttaMersonIntegrator>(sys);
  if (k == "rk3") return std::make_unique<SimTK::RungeKutta3Integrator>(sys);
  if (k == "rk2") return std::make_unique<SimTK::RungeKutta2Integrator>(sys);
  if (k == "semi-explicit-euler2") return std::make_unique<SimTK::SemiExplicitEuler2Integrator>(sys);
  if (k == "semi-explicit-euler") return std::make_unique<SimTK::SemiExplicitEulerIntegrator>(sys, 2.5e-4);
  throw std::invalid_argument("integrator '" + k + "'");
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> a = {
      {"law", "eq22"},   {"integrator", "cpodes"}, {"accuracy", "1e-6"}, {"duration", "0.5"},
      {"mode", "continuous"}, {"rate", "1000"},    {"legs", "4"},        {"torque_limits", "0"},
      {"transition", ""}, {"eps", "1e-2"},         {"interval", "0.01"}, {"reference", ""},
      {"events", ""}, {"fixed", ""}, {"budget", ""}, {"zweights", "1"}};
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const auto eq = s.find('=');
    if (eq == std::string::npos || !a.count(s.substr(0, eq))) {
      std::cerr << "walker-profile: unknown argument '" << s << "' (key=value; keys:";
      for (const auto& [k, v] : a) std::cerr << " " << k;
      std::cerr << ")\n";
      return 2;
    }
    a[s.substr(0, eq)] = s.substr(eq + 1);
  }
  const control::LawId id = control::parseLawId(a["law"]);
  model::Morphology morph = bench::morphologyWithLegs(std::stoi(a["legs"]));
  if (!a["transition"].empty()) morph.contact.transition_velocity = std::stod(a["transition"]);
  const int n = morph.jointCount();

  model::WalkerModel wm(morph);
  long force_evals = 0;
  SimTK::Force::Custom(wm.forces(), new CountingForce(&force_evals));
  host::HostOptions ho;
  ho.law = bench::lawParams(id, n);
  ho.law.pss.eps = std::stod(a["eps"]);
  if (!a["budget"].empty()) ho.law.pss.budget = std::stod(a["budget"]);
  const bool tracking = control::lawInfo(id).tracking;
  if (a["reference"] == "sinusoids" || (a["reference"].empty() && tracking))
    ho.reference = bench::sinusoids(morph);
  ho.mode = host::parseMode(a["mode"]);
  ho.rate_hz = std::stod(a["rate"]);
  ho.torque_limits = a["torque_limits"] == "1";
  host::ControllerHost host(wm.legged(), ho);
  if (!a["events"].empty()) wm.system().addEventHandler(new NoOpEvent(1.0 / std::stod(a["events"])));
  wm.finalize();
  SimTK::State s0 = wm.standingState();
  bench::perturbStance(wm, s0, 1, 0.02, 0.2);
  host.initialize(s0);
  // zweights=0: every z (the ledger, and κ) out of the integrator's error norm.
  if (a["zweights"] == "0") s0.updZWeights() = 0;

  auto integ = makeIntegrator(wm.system(), a["integrator"]);
  integ->setAccuracy(std::stod(a["accuracy"]));
  if (a["integrator"] == "semi-explicit-euler2") integ->setFixedStepSize(2.5e-4);
  if (!a["fixed"].empty()) integ->setFixedStepSize(std::stod(a["fixed"]));
  SimTK::TimeStepper ts(wm.system(), *integ);
  const double duration = std::stod(a["duration"]), dt = std::stod(a["interval"]);

  // E = KE + PE_g - W_act - W_c - W_ext (stops, bodies); Q = KE + ½eᵀK_P e; closure from the law's claim.
  struct Snap { double E, Q; host::Ledger l; };
  auto snap = [&](const SimTK::State& s) {
    wm.system().realize(s, SimTK::Stage::Acceleration);
    const double ke = wm.matter().calcKineticEnergy(s);
    Snap x;
    x.l = host.ledger(s);
    x.E = ke + wm.gravityPotential(s) - x.l.W_act - x.l.W_c - x.l.W_ext();
    x.Q = ke + host.evaluation(s).spring_energy;
    return x;
  };
  const control::Claim& claim = control::lawInfo(id).claim;
  auto closure = [&](const Snap& f, const Snap& x) {
    double r = x.Q - f.Q + (x.l.D_j - f.l.D_j) - (x.l.Pi - f.l.Pi) - (x.l.W_ext() - f.l.W_ext());
    if (claim.A_f) r += x.l.A_f - f.l.A_f;
    if (claim.A_j) r += x.l.A_j - f.l.A_j;
    if (claim.A_c) r += x.l.A_c - f.l.A_c;
    if (claim.W_rot) r -= x.l.W_rot - f.l.W_rot;
    if (claim.U) r -= x.l.U - f.l.U;
    if (claim.closure_supply == control::Supply::W_c) r -= x.l.W_c - f.l.W_c;
    if (claim.closure_supply == control::Supply::W_rel) r -= x.l.W_rel - f.l.W_rel;
    return r;
  };

  const auto wall0 = std::chrono::steady_clock::now();
  const std::clock_t cpu0 = std::clock();  // the process's CPU time (the machine is shared)
  std::string stop;
  double physics = 0, worst_closure = 0, scale = 1;
  long evals_outside = 0;
  try {
    ts.initialize(s0);
    const long before = force_evals;
    const Snap first = snap(integ->getState());
    evals_outside += force_evals - before;
    const long n_out = static_cast<long>(std::ceil(duration / dt - 1e-9));
    for (long k = 1; k <= n_out; ++k) {
      const double target = std::min(k * dt, duration);
      while (integ->getTime() < target) ts.stepTo(target);
      const long b = force_evals;
      const Snap x = snap(integ->getState());
      evals_outside += force_evals - b;
      physics = std::max(physics, std::abs(x.E - first.E));
      scale = std::max(scale, std::abs(x.E));
      if (claim.kind != control::Claim::Kind::none)
        worst_closure = std::max(worst_closure, std::abs(closure(first, x)));
    }
  } catch (const std::exception& e) {
    stop = e.what();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double cpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const double t_end = integ->getTime();
  const long steps = integ->getNumStepsTaken();
  const long evals = force_evals - evals_outside;
  const double acc = std::stod(a["accuracy"]), tol = 10 * acc * scale;
  std::cout << std::setprecision(4);
  std::cout << "walker-profile: " << morph.name << " (n = " << n << "), law " << a["law"] << ", "
            << a["mode"] << (ho.mode == host::Mode::sampled ? " " + a["rate"] + " Hz" : "")
            << (a["events"].empty() ? "" : ", no-op events at " + a["events"] + " Hz")
            << ", " << a["integrator"] << " accuracy " << acc << ", transition velocity "
            << morph.contact.transition_velocity << " m/s, eps " << ho.law.pss.eps << "\n";
  // The spheres the ground contact tests on every evaluation: the feet and the whole-body
  // contact spheres (benchmarks/README.md, "Per-evaluation cost").
  const int spheres = wm.groundContact() ? static_cast<int>(wm.groundContact()->spheres().size()) : 0;
  std::cout << "  contact spheres " << spheres << " (feet " << morph.footCount()
            << ", body spheres " << spheres - morph.footCount() << ")\n";
  if (!stop.empty()) std::cout << "  STOPPED: " << stop << "\n";
  std::cout << "  simulated " << t_end << " s in " << wall << " s wall: " << t_end / wall
            << "x real time\n";
  std::cout << "  steps taken " << steps << " (attempted " << integ->getNumStepsAttempted()
            << ", error-test failures " << integ->getNumErrorTestFailures()
            << ", convergence failures " << integ->getNumConvergenceTestFailures() << ")"
            << ", mean step " << (steps ? t_end / steps * 1e6 : 0) << " us\n";
  std::cout << "  force evaluations " << evals << " (" << (steps ? double(evals) / steps : 0)
            << " per step; integrator realizations " << integ->getNumRealizations()
            << ", Newton iterations " << integ->getNumIterations() << ", projections "
            << integ->getNumProjections() << "), " << (evals ? wall / evals * 1e6 : 0)
            << " us wall, " << (evals ? cpu / evals * 1e6 : 0) << " us CPU per evaluation ("
            << cpu << " s CPU)\n";
  std::cout << "  physics residual " << physics << " J, tolerance " << tol << " J";
  if (claim.kind != control::Claim::Kind::none)
    std::cout << "; closure residual " << worst_closure << " J (" << worst_closure / tol
              << "x tolerance)";
  std::cout << "\n";
  return stop.empty() ? 0 : 1;
}
