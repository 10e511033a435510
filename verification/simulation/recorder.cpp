#include <walker/verification/simulation/recorder.hpp>

#include <cmath>
#include <limits>

namespace walker::sim {

Recorder::Recorder(const host::ControllerHost& host, bool replay)
    : host_(host), replay_(replay), law_(&control::lawEntry(host.options().law.id)) {
  const host::LeggedSystem& sys = host.system();
  const int n = sys.jointCount();
  dense_m_ = control::Measurement(n, sys.footCount());
  seen_m_ = dense_m_;
  torque_limit_.resize(n);
  speed_limit_.resize(n);
  for (int k = 0; k < n; ++k) {
    torque_limit_[k] = host.options().torque_scale * sys.joints[k].torque_limit;
    speed_limit_[k] = sys.joints[k].speed_limit;
  }
}

verify::PlausibilityLimits plausibilityLimits(const host::ControllerHost& host,
                                              const SimTK::State& standing,
                                              std::vector<std::string> body_names) {
  const host::LeggedSystem& sys = host.system();
  verify::PlausibilityLimits L;
  L.known = true;
  L.ground_height = sys.ground_height;
  sys.system.realize(standing, SimTK::Stage::Position);
  L.standing_height =
      sys.matter().getMobilizedBody(sys.base).getBodyOriginLocation(standing)[2] - sys.ground_height;
  L.bodies = std::move(body_names);
  for (const host::ActuatedJoint& j : sys.joints) {
    L.joints.push_back(j.name);
    L.lower.push_back(j.lower);
    L.upper.push_back(j.upper);
  }
  for (const host::Foot& f : sys.feet) {
    L.feet.push_back(f.name);
    L.foot_radius.push_back(f.radius);
  }
  L.slide = 0.5 * L.standing_height;  // 3.8 cm on the arachnid; the friction's creep stays far below
  return L;
}

namespace {

double finiteOrInfinity(double x) {
  return std::isnan(x) ? std::numeric_limits<double>::infinity() : x;
}

}  // namespace

// The torque replay: the law recomputed by its reference from the law table (a built-in
// law's file writes it from the equation, a registered law brings its own), on the dense measurement (ideal tier) or on what the law
// saw at this sample (realistic tier: the sensed record; its model-based fields are still
// checked against the dense ones through the exact record), compared with the torque the
// robot received.
void Recorder::replay(const SimTK::State& s, Sample& out) const {
  const host::HostOptions& ho = host_.options();
  verify::denseMeasurement(host_.system(), ho.reference.get(), s, dense_m_, dense_);
  const verify::Difference d =
      verify::measurementDifference(host_.measurement(s), dense_m_, host_.law().inputs);
  out.measure_error = d.max_abs;
  out.measure_scale = d.scale;
  const control::LawEntry& entry = *law_;
  const bool sampled = ho.mode == host::Mode::sampled;
  out.replayed = static_cast<bool>(entry.reference) &&
                 (!sampled || host_.heldSampleTime(s) == s.getTime());
  if (!out.replayed) return;
  // Rigid feet, sampled: the law read the reactions stored at the sample; the dense
  // measurement again with those forces (h and J_cᵀf_g from them the dense way).
  const bool rigid_sampled = sampled && !host_.system().foot_constraints.empty();
  if (rigid_sampled) {
    const Eigen::Matrix3Xd seen_forces = host_.sampledMeasurement(s).foot_force;
    verify::denseMeasurement(host_.system(), ho.reference.get(), s, seen_m_, dense_, &seen_forces);
  }
  const control::Measurement& input =
      ho.sensing ? host_.sampledMeasurement(s) : rigid_sampled ? seen_m_ : dense_m_;
  control::LawState ls;
  ls.kappa = host_.kappa(s);
  const control::ReferenceTorque ref = entry.reference(ho.law, input, ls);
  const Eigen::VectorXd& ref_tau = ref.tau;
  out.replay_scale = std::max(1.0, ref.scale);
  const Eigen::VectorXd law = host_.lawTorque(s), applied = host_.appliedTorque(s);
  if (ref_tau.size() != law.size()) {  // a reference of the wrong size replays nothing right
    out.replay_error = out.replay_applied_error = std::numeric_limits<double>::infinity();
    return;
  }
  const Eigen::VectorXd expect =
      ho.torque_limits ? verify::referenceLimits(ref_tau, dense_m_.qdot, torque_limit_, speed_limit_)
                       : ref_tau;
  out.replay_error = finiteOrInfinity((law - ref_tau).cwiseAbs().maxCoeff());
  out.replay_applied_error = finiteOrInfinity((applied - expect).cwiseAbs().maxCoeff());
}

Sample::EnergyTerms Recorder::energyTerms(const SimTK::State& s) const {
  const host::LeggedSystem& sys = host_.system();
  const SimTK::SimbodyMatterSubsystem& matter = sys.matter();
  Sample::EnergyTerms t;
  t.kinetic_energy = matter.calcKineticEnergy(s);
  const SimTK::Vec3 pc = matter.calcSystemMassCenterLocationInGround(s);
  t.potential_gravity = sys.totalMass() * sys.gravity * (pc[2] - sys.ground_height);
  t.spring_energy = host_.evaluation(s).spring_energy;
  t.ledger = host_.ledger(s);
  return t;
}

Sample Recorder::record(const SimTK::State& s) const {
  const host::LeggedSystem& sys = host_.system();
  const SimTK::SimbodyMatterSubsystem& matter = sys.matter();
  sys.system.realize(s, SimTK::Stage::Acceleration);
  Sample out;
  out.t = s.getTime();
  const Eigen::VectorXd tau = host_.appliedTorque(s);
  const control::Measurement& meas = host_.measurement(s);
  const control::Evaluation& e = host_.evaluation(s);
  auto copy = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  out.q = copy(meas.q);
  out.qdot = copy(meas.qdot);
  out.q_des = copy(meas.q_des);
  out.qdot_des = copy(meas.qdot_des);
  out.tau = copy(tau);
  out.tau_law = copy(host_.lawTorque(s));
  out.tau_pss = copy(e.tau_pss);
  const int nf = sys.footCount();
  out.foot_force.resize(3 * nf);
  for (int i = 0; i < nf; ++i)
    for (int a = 0; a < 3; ++a) out.foot_force[3 * i + a] = meas.foot_force(a, i);
  out.feet_in_contact = static_cast<int>(meas.foot_in_contact.sum());
  out.foot_centre.resize(3 * nf);
  for (int i = 0; i < nf; ++i) {
    const host::Foot& f = sys.feet[i];
    const SimTK::Vec3 c = matter.getMobilizedBody(f.body).findStationLocationInGround(s, f.centre_B);
    for (int a = 0; a < 3; ++a) out.foot_centre[3 * i + a] = c[a];
  }
  const SimTK::Vec3 pc = matter.calcSystemMassCenterLocationInGround(s);
  for (int a = 0; a < 3; ++a) {
    out.com[a] = pc[a];
    out.com_vel[a] = meas.v_c[a];
  }
  const SimTK::MobilizedBody& base = matter.getMobilizedBody(sys.base);
  const SimTK::Transform& X = base.getBodyTransform(s);
  const SimTK::Vec3 ypr = X.R().convertThreeAxesRotationToThreeAngles(
      SimTK::BodyRotationSequence, SimTK::ZAxis, SimTK::YAxis, SimTK::XAxis);
  const SimTK::SpatialVec& V = base.getBodyVelocity(s);
  for (int a = 0; a < 3; ++a) {
    out.trunk_pos[a] = X.p()[a];
    out.trunk_rpy[a] = ypr[2 - a];
    out.trunk_omega[a] = V[0][a];
    out.trunk_vel[a] = V[1][a];
  }
  const Sample::EnergyTerms energy = energyTerms(s);
  out.weight = sys.totalMass() * sys.gravity;
  out.kinetic_energy = energy.kinetic_energy;
  out.potential_gravity = energy.potential_gravity;
  out.potential_contact = host::contactPotentialEnergy(sys, s);
  out.dissipated_contact = host::contactDissipatedEnergy(sys, s);
  out.ledger = energy.ledger;
  out.ledger_rate = host_.ledgerRates(s);
  out.kappa = host_.kappa(s);
  out.kappa_used = e.kappa;
  out.sigma = e.sigma;
  out.pss_power = e.pss_power;
  out.pss_active = e.pss_active;
  out.p_s = e.p_s;
  out.sigma_applied = e.sigma_applied;
  out.a_f = e.a_f;
  out.a_j = e.a_j;
  out.a_c = e.a_c;
  out.U_rate = e.U_rate;
  control::LawState state;
  state.kappa = out.kappa;
  for (const control::LawOutput& o : law_->outputs) out.law_outputs.push_back(o.value(e, state));
  out.spring_energy = energy.spring_energy;
  out.max_abs_tau_pss = e.tau_pss.cwiseAbs().maxCoeff();
  out.e_inf = (meas.q_des - meas.q).cwiseAbs().maxCoeff();
  out.u_norm = s.getU().norm();
  // Every body's pose (the base, then the body each joint moves), and what the law saw at
  // the last sample: the sensed record in sampled mode; in continuous mode the exact one.
  auto pose = [&](const SimTK::MobilizedBody& b) {
    const SimTK::Transform& X_GB = b.getBodyTransform(s);
    const SimTK::Quaternion quat = X_GB.R().convertRotationToQuaternion();
    for (int a = 0; a < 3; ++a) out.body_pose.push_back(X_GB.p()[a]);
    for (int a = 0; a < 4; ++a) out.body_pose.push_back(quat[a]);
  };
  out.body_pose.reserve(7 * (sys.jointCount() + 1));
  pose(base);
  for (const host::ActuatedJoint& j : sys.joints) pose(matter.getMobilizedBody(j.body));
  out.body_ground_force.reserve(sys.jointCount() + 1);
  out.body_ground_force.push_back(host_.bodyGroundForce(s, sys.base));
  for (const host::ActuatedJoint& j : sys.joints)
    out.body_ground_force.push_back(host_.bodyGroundForce(s, j.body));
  const control::Measurement& seen =
      host_.options().mode == host::Mode::sampled ? host_.sampledMeasurement(s) : meas;
  for (int a = 0; a < 3; ++a) out.seen_com_vel[a] = seen.v_c[a];
  out.seen_foot_fz.resize(nf);
  for (int i = 0; i < nf; ++i) out.seen_foot_fz[i] = seen.foot_force(2, i);
  if (replay_) replay(s, out);
  return out;
}

}  // namespace walker::sim
