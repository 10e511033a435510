// The host's sampled mode: the sample instants and the held torque (host_impl.hpp).
#include <walker/controller/simbody/host_impl.hpp>

namespace walker::host {

// measure_reaction (rigid feet): store the reactions now, under the torque held until
// now, as the ones the law reads (false at initialize: the stored estimate stays).
void ControllerHost::Impl::sample(State& s, bool measure_reaction) const {
  if (heldTime(s) == s.getTime()) return;
  if (rigid_ && measure_reaction) {
    sys_.system.realize(s, Stage::Acceleration);
    Eigen::Matrix3Xd F(3, nf_);
    reactions(s, F);
    SimTK::Value<Eigen::Matrix3Xd>::updDowncast(s.updDiscreteVariable(sub_, reaction_)) = F;
    s.markCacheValueNotRealized(sub_, cache_);
  }
  ensureCache(s);
  // The cache entry is this State's own: its scratch (sensed record, Jacobian buffers)
  // is written through updCacheEntry, which leaves the entry realized.
  HostCache& c = SimTK::Value<HostCache>::updDowncast(s.updCacheEntry(sub_, cache_));
  Eigen::VectorXd tau;
  if (opts_.sensing) {
    control::SensorState st =
        SimTK::Value<control::SensorState>::downcast(s.getDiscreteVariable(sub_, sensor_));
    control::sense(opts_.sensors, 1.0 / opts_.rate_hz, c.m, st, c.sensed);
    if (opts_.sensors.gaf != control::GafSource::exact) {
      estimateContactTerms(s, c.sensed, c.F_bodies, c.gen);
    }
    control::LawState ls;
    ls.kappa = s.getZ(sub_)[z0_ + kKappa];
    evaluateLaw(c.sensed, ls, c.sensed_eval);
    tau = c.sensed_eval.tau;
    SimTK::Value<control::Measurement>::updDowncast(s.updDiscreteVariable(sub_, seen_)) =
        c.sensed;
    SimTK::Value<control::SensorState>::updDowncast(s.updDiscreteVariable(sub_, sensor_)) = st;
  } else {
    tau = c.eval.tau;  // copied before the discrete variables' update invalidates the cache
    SimTK::Value<control::Measurement>::updDowncast(s.updDiscreteVariable(sub_, seen_)) = c.m;
  }
  if (opts_.hold_override) opts_.hold_override(tau);
  SimTK::Value<Eigen::VectorXd>::updDowncast(s.updDiscreteVariable(sub_, held_)) = tau;
  SimTK::Value<double>::updDowncast(s.updDiscreteVariable(sub_, held_t_)) = s.getTime();
}

void ControllerHost::Impl::initialize(State& s) const {
  SimTK::Value<control::SensorState>::updDowncast(s.updDiscreteVariable(sub_, sensor_)) =
      control::SensorState(n_);
  SimTK::Vector& z = s.updZ(sub_);
  for (int i = 0; i < kSlots; ++i) z[z0_ + i] = 0;
  z[z0_ + kKappa] = 1.0;
  SimTK::Value<double>::updDowncast(s.updDiscreteVariable(sub_, held_t_)) =
      std::numeric_limits<double>::quiet_NaN();
  if (rigid_) {
    SimTK::Value<Eigen::Matrix3Xd>::updDowncast(s.updDiscreteVariable(sub_, reaction_)) =
        staticReactions(s);
    s.markCacheValueNotRealized(sub_, cache_);
  }
  sys_.system.realize(s, Stage::Velocity);
  if (opts_.mode == Mode::sampled) sample(s, false);
}

// Rigid feet, the reactions the law reads before any was measured: the least-norm
// forces at the Balls' points that carry the robot's weight statically (the base's
// rows of the balance at rest, J_bᵀF = G_b).  At a set point they make the rest an
// exact equilibrium of the laws that cancel them (docs/theory.md section 8.6).
Eigen::Matrix3Xd ControllerHost::Impl::staticReactions(const State& s) const {
  const SimTK::SimbodyMatterSubsystem& matter = sys_.matter();
  sys_.system.realize(s, Stage::Position);
  SimTK::Array_<SimTK::MobilizedBodyIndex> bodies;
  SimTK::Array_<Vec3> stations;
  for (int i = 0; i < nf_; ++i) {
    bodies.push_back(sys_.feet[i].body);
    stations.push_back(ball(i).getPointOnBody2(s));
  }
  SimTK::Matrix J;
  matter.calcStationJacobian(s, bodies, stations, J);  // 3 nf x nu
  SimTK::Vector Ms;
  matter.multiplyByM(s, s_z_, Ms);
  Eigen::MatrixXd A(6, 3 * nf_);  // J_bᵀ
  Eigen::VectorXd G_b(6);
  for (int r = 0; r < 6; ++r) {
    G_b[r] = sys_.gravity * Ms[base_u_ + r];
    for (int c = 0; c < 3 * nf_; ++c) A(r, c) = J(c, base_u_ + r);
  }
  const Eigen::VectorXd F = A.transpose() * (A * A.transpose()).ldlt().solve(G_b);
  return Eigen::Map<const Eigen::Matrix3Xd>(F.data(), 3, nf_);
}

namespace {

// Sampled mode: the law is evaluated at t_k = k / rate and its torque held.  The sample
// instants are computed as k / rate (not by adding intervals), so that a driver that
// steps to k / rate lands on them exactly (verification/simulation/simulation.cpp does).
class SampleHandler : public SimTK::ScheduledEventHandler {
 public:
  SampleHandler(const ControllerHost::Impl* impl, double rate) : impl_(impl), rate_(rate) {}
  SimTK::Real getNextEventTime(const State& s, bool include_current) const override {
    const double t = s.getTime();
    double k = std::floor(t * rate_);
    while (k > 0 && k / rate_ > t) k -= 1;
    while ((k + 1) / rate_ <= t) k += 1;
    return include_current && k / rate_ == t ? t : (k + 1) / rate_;
  }
  void handleEvent(State& s, SimTK::Real, bool&) const override { impl_->sample(s); }

 private:
  const ControllerHost::Impl* impl_;
  double rate_;
};

}  // namespace

SimTK::ScheduledEventHandler* detail::newSampleHandler(const ControllerHost::Impl* impl,
                                                       double rate) {
  return new SampleHandler(impl, rate);
}

}  // namespace walker::host
