// The host's Force (see host_impl.hpp for its other files).
#include <walker/controller/simbody/host_impl.hpp>

#include <stdexcept>
#include <string>

namespace walker::host {

void ControllerHost::Impl::realizeTopology(State& s) const {
  const int n = n_;
  z0_ = s.allocateZ(sub_, SimTK::Vector(kSlots, 0.0));
  // The held torque is read where it is applied (calcForce, the ledger), never cached:
  // changing it invalidates Dynamics only.
  held_ = s.allocateDiscreteVariable(sub_, Stage::Dynamics,
                                     new SimTK::Value<Eigen::VectorXd>(Eigen::VectorXd::Zero(n)));
  held_t_ = s.allocateDiscreteVariable(
      sub_, Stage::Report,
      new SimTK::Value<double>(std::numeric_limits<double>::quiet_NaN()));
  const int nf = nf_;
  sensor_ = s.allocateDiscreteVariable(
      sub_, Stage::Dynamics, new SimTK::Value<control::SensorState>(control::SensorState(n)));
  seen_ = s.allocateDiscreteVariable(
      sub_, Stage::Report, new SimTK::Value<control::Measurement>(control::Measurement(n, nf)));
  cache_ = s.allocateLazyCacheEntry(
      sub_, Stage::Velocity,
      new SimTK::Value<HostCache>(HostCache(n, nf, sys_.matter().getNumBodies())));
  // Rigid feet: the reaction forces the law reads (the last sample's, stored there; the
  // law's cache is marked stale by hand when they change), and the exact evaluation with
  // the reactions now, which exist once the matter subsystem has realized Acceleration
  // (computed in realizeAcceleration or on demand after realizing it; it depends on
  // Dynamics: the forces applied).
  reaction_ = s.allocateDiscreteVariable(
      sub_, Stage::Dynamics, new SimTK::Value<Eigen::Matrix3Xd>(Eigen::Matrix3Xd::Zero(3, nf)));
  exact_ = s.allocateLazyCacheEntry(
      sub_, Stage::Dynamics,
      new SimTK::Value<HostCache>(HostCache(n, nf, sys_.matter().getNumBodies())));
}

// The mobilizers' q and u indices, the base's first u and s_z, once the matter
// subsystem has allocated them (Model stage; the matter subsystem realizes first).
void ControllerHost::Impl::realizeModel(State& s) const {
  const SimTK::SimbodyMatterSubsystem& matter = sys_.matter();
  std::vector<SimTK::UIndex> u(n_);
  std::vector<SimTK::QIndex> q(n_);
  for (int k = 0; k < n_; ++k) {
    const SimTK::MobilizedBody& mb = matter.getMobilizedBody(sys_.joints[k].body);
    if (mb.getNumU(s) != 1 || mb.getNumQ(s) != 1)
      throw std::invalid_argument("legged system: joints[" + std::to_string(k) + "] ('" +
                                  sys_.joints[k].name + "') has " +
                                  std::to_string(mb.getNumQ(s)) + " q and " +
                                  std::to_string(mb.getNumU(s)) +
                                  " u: expected a mobilizer with one of each (Pin, Slider)");
    u[k] = mb.getFirstUIndex(s);
    q[k] = mb.getFirstQIndex(s);
  }
  u_ = std::move(u);
  q_ = std::move(q);
  foot_mobods_.clear();
  for (const Foot& f : sys_.feet) foot_mobods_.push_back(&matter.getMobilizedBody(f.body));
  body_mobods_.clear();
  for (const BodyMass& b : sys_.bodies) body_mobods_.push_back(&matter.getMobilizedBody(b.body));
  base_u_ = matter.getMobilizedBody(sys_.base).getFirstUIndex(s);
  s_z_ = SimTK::Vector(matter.getNumMobilities(), 0.0);
  s_z_[base_u_ + 5] = 1.0;  // u_b = [ω; v] in Ground: v_z is the sixth
}

void ControllerHost::Impl::calcForce(const State& s, SimTK::Vector_<SpatialVec>&,
                                     SimTK::Vector_<Vec3>&, SimTK::Vector& mobility_forces) const {
  const HostCache& c = ensureCache(s);
  for (int k = 0; k < n_; ++k)
    mobility_forces[u_[k]] += appliedTorque(s, c, k) + stopTorque(c.m, k);
}

// Rigid feet: the exact measurement and evaluation, with the reactions now (the matter
// subsystem realized to Acceleration).
const HostCache& ControllerHost::Impl::ensureExact(const State& s) const {
  if (s.isCacheValueRealized(sub_, exact_))
    return SimTK::Value<HostCache>::downcast(s.getCacheEntry(sub_, exact_));
  HostCache& c = SimTK::Value<HostCache>::updDowncast(s.updCacheEntry(sub_, exact_));
  Eigen::Matrix3Xd F(3, nf_);
  reactions(s, F);
  fillInto(s, c.m, c.F_bodies, c.gen, c.Ms, &F);
  evaluate(s, c);
  s.markCacheValueRealized(sub_, exact_);
  return c;
}

// What the public accessors read: the exact one (rigid feet: realizing Acceleration).
const HostCache& ControllerHost::Impl::ensurePublic(const State& s) const {
  if (!rigid_) return ensureCache(s);
  sys_.system.realize(s, Stage::Acceleration);
  return ensureExact(s);
}

const char* contactFeedback(control::LawId id) {
  const control::LawInfo& info = control::lawInfo(id);
  if (info.inputs.h) return "-h_j in its torque, u_b^T h_b in sigma";
  if (info.inputs.JcT_fg) return "J_c^T f_g in its torque, v_c . f_g in sigma";
  if (info.inputs.f_g) return "v_c . f_g in sigma";
  if (!control::isBuiltinLaw(id)) return "a registered law may read any measured field";
  return "";
}

bool feedsContactForces(control::LawId id) { return contactFeedback(id)[0] != '\0'; }

ControllerHost::ControllerHost(const LeggedSystem& sys, HostOptions options) {
  if (sys.system.systemTopologyHasBeenRealized())
    throw std::logic_error("ControllerHost: the System's topology is already realized (add the "
                           "host first; the walker's: before WalkerModel::finalize())");
  validate(sys);
  const int n = sys.jointCount();
  const control::LawInfo& info = control::lawInfo(options.law.id);  // an unknown id throws
  if (options.torque_limits && control::lawEntry(options.law.id).state.kappa &&
      options.law.law36.torque_limits.size() == 0) {
    // Law (36) on real actuators: its PSS budget includes the torque headroom left.
    options.law.law36.torque_limits.resize(n);
    for (int k = 0; k < n; ++k)
      options.law.law36.torque_limits[k] = options.torque_scale * sys.joints[k].torque_limit;
  }
  control::validate(options.law, n);
  if (options.reference && options.reference->jointCount() != n)
    throw std::invalid_argument("reference: " + std::to_string(options.reference->jointCount()) +
                                " joints, the model has " + std::to_string(n));
  if (options.mode == Mode::continuous && control::hasDeadBand(options.law.pss.form) &&
      info.has_pss)
    throw std::invalid_argument(
        std::string("pss form '") + control::toString(options.law.pss.form) +
        "' in continuous mode: its dead band switches the torque discontinuously and "
        "stalls every integrator (docs/theory.md section 3); use --pss regularized, "
        "or --mode sampled");
  if (options.sensing && options.mode != Mode::sampled)
    throw std::invalid_argument(
        "sensing (the realistic tier) needs sampled mode: the sensor filters run at the "
        "control rate");
  if (options.sensing) control::validate(options.sensors);
  if (options.mode == Mode::sampled && !(options.rate_hz > 0 && std::isfinite(options.rate_hz)))
    throw std::invalid_argument("rate " + std::to_string(options.rate_hz) +
                                " Hz: expected a finite control rate > 0");
  if (!sys.foot_constraints.empty() && options.mode == Mode::continuous &&
      feedsContactForces(options.law.id))
    throw std::invalid_argument(
        std::string("law '") + control::toString(options.law.id) +
        "' in continuous mode on rigid feet: it feeds the contact forces back (" +
        contactFeedback(options.law.id) +
        "), and on rigid feet those are the constraints' reactions, which depend on the "
        "torque: an algebraic loop that has in general no solution with four point feet "
        "(docs/theory.md section 8.6); use --mode sampled (the law reads the reactions "
        "measured at each sample, under the torque held until then)");
  const bool sampled = options.mode == Mode::sampled;
  const double rate = options.rate_hz;
  impl_ = new Impl(sys, std::move(options), sys.forces.getMySubsystemIndex());
  SimTK::Force::Custom(sys.forces, impl_);  // the force subsystem owns impl_
  if (sampled) sys.system.addEventHandler(detail::newSampleHandler(impl_, rate));
}

ControllerHost::~ControllerHost() = default;

const HostOptions& ControllerHost::options() const { return impl_->options(); }
const LeggedSystem& ControllerHost::system() const { return impl_->system(); }
const control::LawInfo& ControllerHost::law() const { return impl_->law(); }
void ControllerHost::initialize(State& s) const { impl_->initialize(s); }
const control::Measurement& ControllerHost::measurement(const State& s) const {
  return impl_->ensurePublic(s).m;
}
const control::Evaluation& ControllerHost::evaluation(const State& s) const {
  return impl_->ensurePublic(s).eval;
}
Eigen::VectorXd ControllerHost::appliedTorque(const State& s) const {
  const int n = system().jointCount();
  Eigen::VectorXd tau(n);
  const auto& c = impl_->ensureCache(s);
  for (int k = 0; k < n; ++k) tau[k] = impl_->appliedTorque(s, c, k);
  return tau;
}
Eigen::VectorXd ControllerHost::lawTorque(const State& s) const {
  const int n = system().jointCount();
  Eigen::VectorXd tau(n);
  const auto& c = impl_->ensureCache(s);
  for (int k = 0; k < n; ++k) tau[k] = impl_->lawTorque(s, c, k);
  return tau;
}
double ControllerHost::heldSampleTime(const State& s) const {
  return options().mode == Mode::sampled ? impl_->heldTime(s)
                                         : std::numeric_limits<double>::quiet_NaN();
}
Powers ControllerHost::powers(const State& s) const {
  const auto& x = impl_->ensurePublic(s);
  return impl_->powers(s, impl_->ensureCache(s), x);
}
Ledger ControllerHost::ledger(const State& s) const { return impl_->ledger(s); }
Ledger ControllerHost::ledgerRates(const State& s) const { return impl_->ledgerRates(s); }
double ControllerHost::kappa(const State& s) const { return impl_->kappa(s); }
double ControllerHost::bodyGroundForce(const State& s, SimTK::MobilizedBodyIndex b) const {
  const auto& fz = impl_->ensureCache(s).ground.fz;
  return b >= 0 && b < static_cast<int>(fz.size()) ? fz[b] : 0.0;
}
void ControllerHost::sample(State& s) const { impl_->sample(s); }
const control::Measurement& ControllerHost::sampledMeasurement(const State& s) const {
  return impl_->seen(s);
}

void ControllerHost::fillMeasurement(const State& s, control::Measurement& m) const {
  SimTK::Vector_<SpatialVec> F(system().matter().getNumBodies());
  SimTK::Vector gen(s.getNU()), Ms(s.getNU());
  if (system().foot_constraints.empty()) return impl_->fillInto(s, m, F, gen, Ms, nullptr);
  system().system.realize(s, SimTK::Stage::Acceleration);
  Eigen::Matrix3Xd R(3, system().footCount());
  impl_->reactions(s, R);
  impl_->fillInto(s, m, F, gen, Ms, &R);
}

}  // namespace walker::host
