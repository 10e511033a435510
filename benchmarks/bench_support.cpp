#include <walker/benchmarks/bench_support.hpp>

#include <walker/verification/checks/checks.hpp>
#include <walker/verification/runner/runner.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>

namespace walker::bench {

using SimTK::MobilizedBodyIndex;
using SimTK::Stage;
using SimTK::State;
using SimTK::Vec3;

model::Morphology morphologyWithLegs(int legs) {
  const model::Morphology base = model::preset("arachnid");
  return legs == 4 ? base : model::withLegCount(base, legs);
}

control::LawParams lawParams(control::LawId id, int n) {
  control::LawParams p;
  p.id = id;
  p.gains = control::Gains::defaults(n);
  p.pss.form = control::PssForm::regularized;
  p.pss.eps = 1e-2;
  if (id == control::LawId::eq36) p.pss.budget = 1.5;
  return p;
}

std::shared_ptr<const control::Reference> sinusoids(const model::Morphology& m) {
  const int n = m.jointCount();
  Eigen::VectorXd q0(n), a(n), f(n), phi(n);
  for (int k = 0; k < n; ++k) {
    q0[k] = m.posture[k];
    a[k] = 0.05;
    f[k] = n > 1 ? 0.5 + static_cast<double>(k) / (n - 1) : 1.0;
    phi[k] = 2 * M_PI * k / n;
  }
  return std::make_shared<control::Sinusoids>(q0, a, f, phi);
}

void perturbStance(const model::WalkerModel& wm, State& s, std::uint64_t seed, double dq,
                   double dqdot) {
  verify::SplitMix64 rng(seed);
  const verify::InitialState x = verify::perturbedJoints(wm.morphology(), rng, dq, dqdot);
  wm.setPose(s, x.q, 0, 0, 0, 0, wm.staticPenetration());
  const auto& joints = wm.joints();
  for (size_t k = 0; k < joints.size(); ++k) s.updU()[joints[k].u] = x.qdot[k];
}

SimTK::State restore(const SimTK::System& sys, const State& snapshot) {
  State s = snapshot;
  s.invalidateAllCacheAtOrAbove(Stage::Instance);
  sys.realize(s, Stage::Acceleration);
  return s;
}

namespace {

std::unique_ptr<Walker> buildWalker(int legs) {
  auto w = std::make_unique<Walker>();
  w->legs = legs;
  w->morph = morphologyWithLegs(legs);
  w->n = w->morph.jointCount();
  w->model = std::make_unique<model::WalkerModel>(w->morph);
  host::HostOptions ho;
  ho.law = lawParams(control::LawId::eq22, w->n);
  w->host = std::make_unique<host::ControllerHost>(w->model->legged(), ho);
  w->model->finalize();
  State s = w->model->standingState();
  perturbStance(*w->model, s, 7, 0.05, 0.5);
  w->host->initialize(s);
  SimTK::CPodesIntegrator integ(w->model->system(), SimTK::CPodes::BDF, SimTK::CPodes::Newton);
  integ.setAccuracy(1e-6);
  SimTK::TimeStepper ts(w->model->system(), integ);
  ts.initialize(s);
  for (int k = 1; k <= 20; ++k)  // output intervals of 10 ms, as sim::Simulation steps
    while (integ.getTime() < 0.01 * k) ts.stepTo(0.01 * k);
  w->warm = restore(w->model->system(), integ.getState());
  w->feet_in_contact =
      static_cast<int>(w->host->measurement(w->warm).foot_in_contact.sum());

  w->bare = std::make_unique<model::WalkerModel>(w->morph);
  w->bare->finalize();
  w->warm_bare = w->bare->standingState();
  if (w->warm_bare.getNQ() != w->warm.getNQ() || w->warm_bare.getNU() != w->warm.getNU())
    throw std::logic_error("bare and hosted walkers differ in q or u");
  w->warm_bare.setTime(w->warm.getTime());
  w->warm_bare.updQ() = w->warm.getQ();
  w->warm_bare.updU() = w->warm.getU();
  w->warm_bare = restore(w->bare->system(), w->warm_bare);
  return w;
}

}  // namespace

const Walker& walker(int legs) {
  static std::map<int, std::unique_ptr<Walker>> cache;
  auto& slot = cache[legs];
  if (!slot) slot = buildWalker(legs);
  return *slot;
}

double maxDifference(const control::Measurement& a, const control::Measurement& b) {
  double d = 0;
  auto upd = [&d](const auto& x, const auto& y) { d = std::max(d, (x - y).cwiseAbs().maxCoeff()); };
  upd(a.G_b, b.G_b);
  upd(a.G_j, b.G_j);
  upd(a.h_b, b.h_b);
  upd(a.h_j, b.h_j);
  upd(a.JcT_fg, b.JcT_fg);
  upd(a.f_g, b.f_g);
  upd(a.v_c, b.v_c);
  upd(a.foot_p_rel, b.foot_p_rel);
  upd(a.foot_v_rel, b.foot_v_rel);
  upd(a.foot_force, b.foot_force);
  return d;
}

double closureResidual(control::LawId id, const sim::Sample& s0, const sim::Sample& s) {
  const control::Claim& c = control::lawInfo(id).claim;
  if (c.kind == control::Claim::Kind::none) return std::numeric_limits<double>::quiet_NaN();
  return verify::closureResidual(c, s0, s);
}

std::string cpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  return "unknown";
}

}  // namespace walker::bench
