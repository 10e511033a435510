#include "verification/simulation.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "verification/run_limits.hpp"

namespace walker::sim {

const char* toString(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::cpodes: return "cpodes";
    case IntegratorKind::rk_merson: return "rk-merson";
    case IntegratorKind::rk3: return "rk3";
    case IntegratorKind::semi_explicit_euler2: return "semi-explicit-euler2";
  }
  return "?";
}

IntegratorKind parseIntegrator(const std::string& s) {
  for (auto k : {IntegratorKind::cpodes, IntegratorKind::rk_merson, IntegratorKind::rk3,
                 IntegratorKind::semi_explicit_euler2})
    if (s == toString(k)) return k;
  throw std::invalid_argument("integrator '" + s +
                              "': expected cpodes, rk-merson, rk3 or semi-explicit-euler2");
}

namespace {

std::unique_ptr<SimTK::Integrator> makeIntegrator(const SimTK::System& sys,
                                                  const SimOptions& o) {
  std::unique_ptr<SimTK::Integrator> integ;
  switch (o.integrator) {
    case IntegratorKind::cpodes:
      integ = std::make_unique<SimTK::CPodesIntegrator>(sys, SimTK::CPodes::BDF,
                                                        SimTK::CPodes::Newton);
      break;
    case IntegratorKind::rk_merson:
      integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(sys);
      break;
    case IntegratorKind::rk3:
      integ = std::make_unique<SimTK::RungeKutta3Integrator>(sys);
      break;
    case IntegratorKind::semi_explicit_euler2:
      integ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(sys);
      integ->setFixedStepSize(o.fixed_step);
      break;
  }
  integ->setAccuracy(o.accuracy);
  return integ;
}

void validate(const SimOptions& o) {
  auto bad = [](const char* field, double v, const char* expected) {
    std::ostringstream os;
    os << field << " = " << v << ": expected " << expected;
    throw std::invalid_argument(os.str());
  };
  if (!(o.duration > 0 && o.duration <= verify::limits::kMaxDuration))
    bad("duration", o.duration, "> 0 and <= 1e4 s");
  if (!(o.output_interval > 0 && std::isfinite(o.output_interval)))
    bad("output interval", o.output_interval, "> 0");
  if (o.duration / o.output_interval > verify::limits::kMaxOutputSamples)
    bad("output interval", o.output_interval, "at least duration / 1e7 (at most 1e7 output samples)");
  if (!(o.accuracy > 0 && o.accuracy < 1)) bad("accuracy", o.accuracy, "in (0, 1)");
  if (!(o.fixed_step > 0 && std::isfinite(o.fixed_step))) bad("fixed step", o.fixed_step, "> 0");
}

bool allFinite(const SimTK::State& s) {
  for (const SimTK::Vector* v : {&s.getQ(), &s.getU(), &s.getZ()})
    for (int i = 0; i < v->size(); ++i)
      if (!std::isfinite((*v)[i])) return false;
  return true;
}

}  // namespace

Simulation::Simulation(const model::Morphology& morphology, host::HostOptions host_options,
                       SimOptions sim_options)
    : model_(std::make_unique<model::WalkerModel>(morphology)), opts_(sim_options) {
  validate(opts_);
  host_ = std::make_unique<host::ControllerHost>(*model_, std::move(host_options));
  model_->finalize();
  initial_ = model_->standingState();
}

Simulation::~Simulation() = default;

Sample Simulation::sampleAt(const SimTK::State& s) const {
  const model::WalkerModel& m = *model_;
  m.system().realize(s, SimTK::Stage::Acceleration);
  Sample out;
  out.t = s.getTime();
  const Eigen::VectorXd tau = host_->appliedTorque(s);
  const control::Measurement& meas = host_->measurement(s);
  const control::Evaluation& e = host_->evaluation(s);
  auto copy = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  out.q = copy(meas.q);
  out.qdot = copy(meas.qdot);
  out.q_des = copy(meas.q_des);
  out.qdot_des = copy(meas.qdot_des);
  out.tau = copy(tau);
  out.tau_pss = copy(e.tau_pss);
  out.foot_force.resize(3 * m.footCount());
  for (int i = 0; i < m.footCount(); ++i)
    for (int a = 0; a < 3; ++a) out.foot_force[3 * i + a] = meas.foot_force(a, i);
  out.feet_in_contact = static_cast<int>(meas.foot_in_contact.sum());
  const SimTK::Vec3 pc = m.matter().calcSystemMassCenterLocationInGround(s);
  for (int a = 0; a < 3; ++a) {
    out.com[a] = pc[a];
    out.com_vel[a] = meas.v_c[a];
  }
  const SimTK::Transform& X = m.base().getBodyTransform(s);
  const SimTK::Vec3 ypr = X.R().convertThreeAxesRotationToThreeAngles(
      SimTK::BodyRotationSequence, SimTK::ZAxis, SimTK::YAxis, SimTK::XAxis);
  const SimTK::SpatialVec& V = m.base().getBodyVelocity(s);
  for (int a = 0; a < 3; ++a) {
    out.trunk_pos[a] = X.p()[a];
    out.trunk_rpy[a] = ypr[2 - a];
    out.trunk_omega[a] = V[0][a];
    out.trunk_vel[a] = V[1][a];
  }
  out.kinetic_energy = m.matter().calcKineticEnergy(s);
  out.potential_gravity = m.gravityPotential(s);
  out.potential_contact = m.contactPotential(s);
  out.dissipated_contact = m.contactDissipated(s);
  out.ledger = host_->ledger(s);
  out.kappa = host_->kappa(s);
  out.sigma = e.sigma;
  out.pss_power = e.pss_power;
  out.pss_active = e.pss_active;
  out.f_v = e.f_v;
  out.p_s = e.p_s;
  out.spring_energy = e.spring_energy;
  out.max_abs_tau_pss = e.tau_pss.cwiseAbs().maxCoeff();
  out.e_inf = (meas.q_des - meas.q).cwiseAbs().maxCoeff();
  out.u_norm = s.getU().norm();
  return out;
}

RunResult Simulation::run(const std::function<void(const Sample&)>& on_sample) {
  using Clock = std::chrono::steady_clock;
  const auto wall0 = Clock::now();
  RunResult r;
  SimTK::State s0 = initial_;
  host_->initialize(s0);
  auto integ = makeIntegrator(model_->system(), opts_);
  SimTK::TimeStepper ts(model_->system(), *integ);
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - wall0).count(); };
  try {
    ts.initialize(s0);
    if (on_sample) on_sample(sampleAt(integ->getState()));
    const double t0 = s0.getTime();
    const long n_out = static_cast<long>(std::ceil(opts_.duration / opts_.output_interval - 1e-9));
    for (long k = 1; k <= n_out; ++k) {
      const double target = std::min(t0 + k * opts_.output_interval, t0 + opts_.duration);
      // The first stepTo after initialize may return at the start of the interval.
      while (integ->getTime() < target) {
        ts.stepTo(target);
        if (integ->getNumStepsTaken() > opts_.max_steps) {
          r.stop_reason = "step budget of " + std::to_string(opts_.max_steps) + " steps exceeded";
          break;
        }
        if (elapsed() > opts_.max_wall_seconds) {
          r.stop_reason = "wall-time budget of " + std::to_string(opts_.max_wall_seconds) +
                          " s exceeded";
          break;
        }
      }
      const SimTK::State& s = integ->getState();
      if (!allFinite(s)) {
        r.stop_reason = "non-finite state at t = " + std::to_string(s.getTime());
        break;
      }
      if (on_sample) on_sample(sampleAt(s));
      if (!r.stop_reason.empty()) break;
    }
    r.finished = r.stop_reason.empty();
  } catch (const std::exception& e) {
    r.stop_reason = std::string("integrator failed: ") + e.what();
  }
  r.t_end = integ->getTime();
  r.steps = integ->getNumStepsTaken();
  r.wall_seconds = elapsed();
  return r;
}

CsvWriter::CsvWriter(std::ostream& out, const model::WalkerModel& model) : out_(out) {
  out_ << std::setprecision(10);
  out_ << "t";
  for (const char* prefix : {"q_", "qd_", "tau_", "qdes_", "qddes_", "taupss_"})
    for (const auto& j : model.joints()) out_ << ',' << prefix << j.name;
  for (const auto& f : model.feet())
    for (const char* a : {"x", "y", "z"}) out_ << ",F_" << f.leg << '_' << a;
  out_ << ",com_x,com_y,com_z,com_vx,com_vy,com_vz"
       << ",trunk_x,trunk_y,trunk_z,trunk_roll,trunk_pitch,trunk_yaw"
       << ",trunk_vx,trunk_vy,trunk_vz,trunk_wx,trunk_wy,trunk_wz"
       << ",kinetic_energy,potential_gravity,potential_contact,dissipated_contact"
       << ",actuator_work,contact_work,energy_residual"
       << ",W_rel,W_rot,D_j,Pi,A_f,A_j,A_c,U,U_plus,Pi_eps,Pi_budget,Pi_hold,Pi_flight"
       << ",kappa,sigma,pss_power,pss_active,f_v,p_s,spring_energy,feet_in_contact\n";
}

void CsvWriter::write(const Sample& s) {
  if (!started_) e0_ = s.physicsEnergy(), started_ = true;
  out_ << s.t;
  for (const auto* v : {&s.q, &s.qdot, &s.tau, &s.q_des, &s.qdot_des, &s.tau_pss})
    for (double x : *v) out_ << ',' << x;
  for (double x : s.foot_force) out_ << ',' << x;
  for (const double* a : {s.com, s.com_vel, s.trunk_pos, s.trunk_rpy, s.trunk_vel, s.trunk_omega})
    for (int i = 0; i < 3; ++i) out_ << ',' << a[i];
  const host::Ledger& l = s.ledger;
  out_ << ',' << s.kinetic_energy << ',' << s.potential_gravity << ',' << s.potential_contact
       << ',' << s.dissipated_contact << ',' << l.W_act << ',' << l.W_c << ','
       << s.physicsEnergy() - e0_ << ',' << l.W_rel << ',' << l.W_rot << ',' << l.D_j << ','
       << l.Pi << ',' << l.A_f << ',' << l.A_j << ',' << l.A_c << ',' << l.U << ','
       << l.U_plus << ',' << l.Pi_eps << ',' << l.Pi_budget << ',' << l.Pi_hold << ','
       << l.Pi_flight << ',' << s.kappa << ',' << s.sigma << ',' << s.pss_power << ','
       << (s.pss_active ? 1 : 0) << ',' << s.f_v << ',' << s.p_s << ',' << s.spring_energy
       << ',' << s.feet_in_contact << '\n';
}

}  // namespace walker::sim
