#include <walker/controller/simbody/host.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace walker::host {

using SimTK::SpatialVec;
using SimTK::Stage;
using SimTK::State;
using SimTK::Vec3;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The ground's contact on the bodies that carry no foot: their vertical forces (by
// MobilizedBodyIndex) and their power P_body = Σ (M·ω + F·v_p).
struct BodyGround {
  std::vector<double> fz;
  double P = 0;
};

// Everything computed from a State at Velocity stage, cached lazily in the State.
struct HostCache {
  HostCache() = default;
  HostCache(int n, int n_feet, int n_bodies)
      : m(n, n_feet), eval(n), sensed(n, n_feet), sensed_eval(n),
        ground{std::vector<double>(n_bodies, 0.0), 0.0}, F_bodies(n_bodies, SpatialVec(Vec3(0), Vec3(0))) {}
  control::Measurement m;
  control::Evaluation eval;
  // P_c, P_rel, P_rot (the actuator terms depend on the held torque).
  Powers contact_powers;
  // Whole-body contact (fillInto): the ground's vertical force on each body that is not a
  // foot's, indexed by MobilizedBodyIndex (zero for the feet's bodies and for Ground), and
  // their power P_body.
  BodyGround ground;
  // Scratch of sample(): the sensed measurement and the law's evaluation of it.
  control::Measurement sensed;
  control::Evaluation sensed_eval;
  // Scratch for the O(n) operators (sized on first use, once per State).
  SimTK::Vector_<SpatialVec> F_bodies;
  SimTK::Vector gen, Ms;
};

// The z slots: the ledger's terms in kLedgerTerms order, then κ (law 36's state).
constexpr int kKappa = static_cast<int>(kLedgerSize);
constexpr int kSlots = kKappa + 1;

}  // namespace

class ControllerHost::Impl : public SimTK::Force::Custom::Implementation {
 public:
  Impl(const LeggedSystem& sys, HostOptions opts, SimTK::SubsystemIndex sub)
      : sys_(sys), opts_(std::move(opts)), sub_(sub),
        entry_(control::lawEntry(opts_.law.id)), info_(entry_.info),
        inputs_(opts_.measure_everything ? control::Inputs{true, true, true} : info_.inputs),
        n_(sys_.jointCount()), nf_(sys_.footCount()), mass_(sys_.totalMass()),
        rigid_(!sys_.foot_constraints.empty()) {
    for (const ActuatedJoint& j : sys_.joints)
      stop_k_.push_back(stopStiffness(j.stop_stiffness, j.torque_limit));
  }

  const HostOptions& options() const { return opts_; }
  const LeggedSystem& system() const { return sys_; }
  const control::LawInfo& law() const { return info_; }

  void realizeTopology(State& s) const override {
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
  void realizeModel(State& s) const override {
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
    base_u_ = matter.getMobilizedBody(sys_.base).getFirstUIndex(s);
    s_z_ = SimTK::Vector(matter.getNumMobilities(), 0.0);
    s_z_[base_u_ + 5] = 1.0;  // u_b = [ω; v] in Ground: v_z is the sixth
  }

  void calcForce(const State& s, SimTK::Vector_<SpatialVec>&, SimTK::Vector_<Vec3>&,
                 SimTK::Vector& mobility_forces) const override {
    const HostCache& c = ensureCache(s);
    for (int k = 0; k < n_; ++k)
      mobility_forces[u_[k]] += appliedTorque(s, c, k) + stopTorque(c.m, k);
  }

  // The mechanical stop of joint k (HostOptions::joint_stops): zero inside its limits.
  double stopTorque(const control::Measurement& m, int k) const {
    if (!opts_.joint_stops) return 0;
    const ActuatedJoint& j = sys_.joints[k];
    const double q = m.q[k], qdot = m.qdot[k];
    const double kstop = stop_k_[k], d = j.stop_dissipation;
    if (q > j.upper) return -std::max(0.0, kstop * (q - j.upper) * (1 + d * qdot));
    if (q < j.lower) return std::max(0.0, kstop * (j.lower - q) * (1 - d * qdot));
    return 0;
  }

  // The law's torque before the limits: the law's now (continuous) or the held one.
  double lawTorque(const State& s, const HostCache& c, int k) const {
    return opts_.mode == Mode::continuous ? c.eval.tau[k] : held(s)[k];
  }
  const Eigen::VectorXd& held(const State& s) const {
    return SimTK::Value<Eigen::VectorXd>::downcast(s.getDiscreteVariable(sub_, held_)).get();
  }
  double heldTime(const State& s) const {
    return SimTK::Value<double>::downcast(s.getDiscreteVariable(sub_, held_t_)).get();
  }

  // τ_applied,k: lawTorque clamped to the joint's torque limit when limits are on.
  double appliedTorque(const State& s, const HostCache& c, int k) const {
    double tau = lawTorque(s, c, k);
    if (opts_.torque_limits) {
      const ActuatedJoint& j = sys_.joints[k];
      const double lim = opts_.torque_scale * j.torque_limit;
      tau = std::clamp(tau, -lim, lim);
      const double qdot = c.m.qdot[k];
      if (tau * qdot > 0)  // motoring: the torque-speed line
        tau *= std::max(0.0, 1.0 - std::abs(qdot) / j.speed_limit);
    }
    return tau;
  }

  // All powers at the State: the contact ones from the cache, the actuator power and
  // Π = q̇ᵀτ_applied - (q̇ᵀτ_rest + σ) from the torque applied now.
  Powers powers(const State& s, const HostCache& c) const { return powers(s, c, c); }
  // Rigid feet: the torque applied from the law's cache `c`, everything else (the law's
  // exact evaluation, the contact powers) from `x`.
  Powers powers(const State& s, const HostCache& c, const HostCache& x) const {
    const control::Evaluation& e = x.eval;
    Powers p = x.contact_powers;
    p.P_act = p.P_stop = 0;
    for (int k = 0; k < n_; ++k) {
      p.P_act += c.m.qdot[k] * appliedTorque(s, c, k);
      p.P_stop += c.m.qdot[k] * stopTorque(c.m, k);
    }
    p.P_pi = p.P_act - (c.m.qdot.dot(e.tau_rest) + e.sigma);
    // Π = σ(q̇ᵀv - 1) + (σ_applied - σ) q̇ᵀv + q̇ᵀ(τ_applied - τ), since τ = τ_rest + v σ_applied.
    const double qv = c.m.qdot.dot(e.v);
    p.P_pi_eps = e.sigma * (qv - 1.0);
    p.P_pi_budget = (e.sigma_applied - e.sigma) * qv;
    p.P_pi_hold = p.P_act - c.m.qdot.dot(e.tau);
    return p;
  }

  SimTK::Real calcPotentialEnergy(const State&) const override { return 0; }

  // The ledger's integrands: zdot may be written once Velocity is realized; on rigid feet
  // once the reactions exist, at Acceleration.
  void realizeDynamics(const State& s) const override {
    if (!rigid_) writeRates(s, ensureCache(s), ensureCache(s));
  }
  void realizeAcceleration(const State& s) const override {
    if (rigid_) writeRates(s, ensureCache(s), ensureExact(s));
  }

  // `c`: the law's cache (the torque applied); `x`: the exact evaluation (c itself on
  // compliant feet).
  void writeRates(const State& s, const HostCache& c, const HostCache& x) const {
    const control::Evaluation& e = x.eval;
    const Powers p = powers(s, c, x);
    Ledger rate;
    rate.W_act = p.P_act;
    rate.W_c = p.P_c;
    rate.W_stop = p.P_stop;
    rate.W_body = p.P_body;
    rate.W_rel = p.P_rel;
    rate.W_rot = p.P_rot;
    rate.D_j = e.D_rate;
    rate.Pi = p.P_pi;
    rate.Pi_eps = p.P_pi_eps;
    rate.Pi_budget = p.P_pi_budget;
    rate.Pi_hold = p.P_pi_hold;
    const double touching = c.m.foot_in_contact.sum();
    rate.Pi_flight = touching == 0 ? p.P_pi : 0.0;
    rate.Pi_partial = touching > 0 && touching < nf_ ? p.P_pi : 0.0;
    // Q̇ by the work-energy theorem, KE' = P_act + P_c + P_stop + P_body - m g ż_c, and
    // d/dt ½eᵀκK_P e.
    const control::Measurement& m = c.m;
    const Eigen::VectorXd& K_P = opts_.law.gains.K_P;
    const double e_dot_KP_e = (m.qdot_des - m.qdot).dot(K_P.cwiseProduct(e.e));
    const double Vdot = p.P_act + p.P_c + p.P_stop + p.P_body - m.mass * m.g * m.v_c[2] + e.kappa * e_dot_KP_e +
                        0.5 * e.kappa_dot * e.e.dot(K_P.cwiseProduct(e.e));
    // The literal claim's supply rate (docs/theory.md section 4.2): Q̇ ≤ s.
    const control::Claim& cl = info_.claim;
    double supply = 0;
    if (cl.kind == control::Claim::Kind::passivity) {
      supply = cl.literal_supply == control::Supply::W_c     ? p.P_c
               : cl.literal_supply == control::Supply::W_rel ? p.P_rel
                                                             : 0.0;
      if (cl.literal_minus_W_rot) supply -= p.P_rot;
    }
    rate.Q_excess = std::max(0.0, Vdot - supply);
    rate.A_f = e.a_f;
    rate.A_j = e.a_j;
    rate.A_c = e.a_c;
    rate.U = e.U_rate;
    rate.U_plus = std::max(0.0, e.U_rate);
    // Each cause's part where the host finds that cause absent (zero for a right law).
    const control::PssParams& pss = opts_.law.pss;
    const bool has_pss = info_.has_pss;
    if (has_pss && control::pssActive(pss, c.m.qdot)) rate.Pi_eps_active = p.P_pi_eps;
    const double vmax = e.v.cwiseAbs().maxCoeff();
    const double S = pss.budget > 0 && vmax > 0 ? pss.budget / vmax
                                                : std::numeric_limits<double>::infinity();
    if (has_pss && std::abs(e.sigma) <= S) rate.Pi_budget_unclamped = p.P_pi_budget;
    if (entry_.state.kappa && e.U_rate > 0 && kappaCouldPay(s, x))
      rate.U_plus_unexcused = e.U_rate;
    SimTK::Vector& zdot = s.updZDot(sub_);
    for (std::size_t i = 0; i < kLedgerSize; ++i) zdot[z0_ + int(i)] = rate.*kLedgerTerms[i].member;
    zdot[z0_ + kKappa] = e.kappa_dot;
  }

  // Law (36): could a falling κ have paid for the withheld dissipation p_s < 0 here?  Yes
  // while κ is inside (κ_min, 1], eᵀK_P,nom e > 0 and the paying rate 2 p_s/(eᵀK_P,nom e)
  // is within the fall-rate bound.  Decided from the State and the parameters, not from
  // the κ̇ the law reports.
  bool kappaCouldPay(const State& s, const HostCache& c) const {
    const control::Law36Params& k = opts_.law.law36;
    const double kappa = s.getZ(sub_)[z0_ + kKappa];
    if (!(kappa > k.kappa_min && kappa <= 1.0)) return false;
    const double E = (c.m.q_des - c.m.q).cwiseAbs2().dot(opts_.law.gains.K_P);
    if (!(E > 0)) return false;
    return 2.0 * c.eval.p_s / E >= -k.kappa_rate_max;
  }

  // The law's view: on rigid feet with the stored reactions.
  const HostCache& ensureCache(const State& s) const {
    if (s.isCacheValueRealized(sub_, cache_))
      return SimTK::Value<HostCache>::downcast(s.getCacheEntry(sub_, cache_));
    HostCache& c = SimTK::Value<HostCache>::updDowncast(s.updCacheEntry(sub_, cache_));
    fillInto(s, c.m, c.F_bodies, c.gen, c.Ms, rigid_ ? &storedReactions(s) : nullptr,
             &c.ground);
    evaluate(s, c);
    c.contact_powers.P_body = c.ground.P;
    s.markCacheValueRealized(sub_, cache_);
    return c;
  }

  // Rigid feet: the exact measurement and evaluation, with the reactions now (the matter
  // subsystem realized to Acceleration).
  const HostCache& ensureExact(const State& s) const {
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
  const HostCache& ensurePublic(const State& s) const {
    if (!rigid_) return ensureCache(s);
    sys_.system.realize(s, Stage::Acceleration);
    return ensureExact(s);
  }

  const Eigen::Matrix3Xd& storedReactions(const State& s) const {
    return SimTK::Value<Eigen::Matrix3Xd>::downcast(s.getDiscreteVariable(sub_, reaction_)).get();
  }
  const SimTK::Constraint::Ball& ball(int i) const {
    return SimTK::Constraint::Ball::downcast(sys_.matter().getConstraint(sys_.foot_constraints[i]));
  }
  // Each Ball's reaction on its foot, at its point on the foot, in Ground (the matter
  // subsystem realized to Acceleration).  getBallReactionForceOnBody2 returns the
  // multipliers, which are the constraint force on the left-hand side of M u̇ = f - Gᵀλ:
  // the force applied is minus that (measured: a standing robot's feet get -m g/4 from it).
  void reactions(const State& s, Eigen::Matrix3Xd& F) const {
    for (int i = 0; i < nf_; ++i) {
      const Vec3 f = -(sys_.matter().getMobilizedBody(sys_.feet[i].body).getBodyRotation(s) *
                       ball(i).getBallReactionForceOnBody2(s));
      F.col(i) = Eigen::Vector3d(f[0], f[1], f[2]);
    }
  }

  // The law's evaluation and the contact powers of the measurement in `c`.
  void evaluate(const State& s, HostCache& c) const {
    control::LawState ls;
    ls.kappa = s.getZ(sub_)[z0_ + kKappa];
    evaluateLaw(c.m, ls, c.eval);
    // Contact powers: P_c = Σ F_i·v_i, P_rel = Σ F_i·(v_i - v_c), P_rot = ω_b·Σ r_i × F_i.
    const control::Measurement& m = c.m;
    Powers& p = c.contact_powers;
    p.P_rel = 0;
    Vec3 moment(0);
    Eigen::Vector3d F_total = Eigen::Vector3d::Zero();
    for (int i = 0; i < m.footCount(); ++i) {
      const Eigen::Vector3d F = m.foot_force.col(i);
      p.P_rel += F.dot(m.foot_v_rel.col(i));
      F_total += F;
      const Eigen::Vector3d r = m.foot_p_rel.col(i);
      const Eigen::Vector3d rxF = r.cross(F);
      moment += Vec3(rxF.x(), rxF.y(), rxF.z());
    }
    p.P_c = p.P_rel + F_total.dot(m.v_c);
    p.P_rot = m.u_b[0] * moment[0] + m.u_b[1] * moment[1] + m.u_b[2] * moment[2];
  }

  // The measurement of docs/theory.md section 2, exactly, with O(n) operators.  Rigid
  // feet: the contact forces `rigid` (per foot, on the robot, in Ground) at the Balls'
  // points, every foot in contact; compliant feet (rigid null): the contact subsystem's.
  // `ground` (optional): the ground's contact on the other bodies, from the same loop.
  void fillInto(const State& s, control::Measurement& m, SimTK::Vector_<SpatialVec>& F_bodies,
                SimTK::Vector& gen, SimTK::Vector& Ms, const Eigen::Matrix3Xd* rigid,
                BodyGround* ground = nullptr) const {
    const SimTK::SimbodyMatterSubsystem& matter = sys_.matter();
    const int n = n_;
    const SimTK::Vector& u = s.getU();
    m.t = s.getTime();
    for (int k = 0; k < n; ++k) {
      m.q[k] = s.getQ()[q_[k]];
      m.qdot[k] = u[u_[k]];
    }
    if (opts_.reference)
      opts_.reference->evaluate(m.t, m.q_des, m.qdot_des);
    else
      for (int k = 0; k < n; ++k) m.q_des[k] = sys_.posture[k], m.qdot_des[k] = 0;
    m.mass = mass_;
    m.g = sys_.gravity;
    Vec3 p_c, v_c;
    massCentre(s, p_c, v_c);
    m.v_c = Eigen::Vector3d(v_c[0], v_c[1], v_c[2]);
    const int b0 = base_u_;
    for (int i = 0; i < 6; ++i) m.u_b[i] = u[b0 + i];

    // G = g M s_z: gravity acts like a uniform upward acceleration g.  Only for laws that
    // read it; the others see NaN.
    if (inputs_.G) {
      matter.multiplyByM(s, s_z_, Ms);
      for (int i = 0; i < 6; ++i) m.G_b[i] = m.g * Ms[b0 + i];
      for (int k = 0; k < n; ++k) m.G_j[k] = m.g * Ms[u_[k]];
    } else {
      m.G_b.setConstant(kNaN);
      m.G_j.setConstant(kNaN);
    }

    // Contacts: per foot point p_i, material velocity v_i, force F_i on the robot.
    const SimTK::CompliantContactSubsystem& contact = sys_.contact;
    const auto& feet = sys_.feet;
    m.foot_force.setZero();
    m.foot_in_contact.setZero();
    const int nf = nf_;
    // foot_p_rel holds the absolute foot point p_i until p_c is subtracted below; with
    // no contact it is the sphere's lowest point.
    auto p_foot = [&](int i) {
      return Vec3(m.foot_p_rel(0, i), m.foot_p_rel(1, i), m.foot_p_rel(2, i));
    };
    for (int i = 0; i < nf; ++i) {
      const SimTK::MobilizedBody& b = matter.getMobilizedBody(feet[i].body);
      const Vec3 p =
          b.findStationLocationInGround(s, feet[i].centre_B) - Vec3(0, 0, feet[i].radius);
      m.foot_p_rel.col(i) = Eigen::Vector3d(p[0], p[1], p[2]);
    }
    if (rigid)
      for (int i = 0; i < nf; ++i) {
        const SimTK::MobilizedBody& b = matter.getMobilizedBody(feet[i].body);
        const Vec3 p = b.findStationLocationInGround(s, ball(i).getPointOnBody2(s));
        m.foot_p_rel.col(i) = Eigen::Vector3d(p[0], p[1], p[2]);
        m.foot_force.col(i) = rigid->col(i);
        m.foot_in_contact[i] = 1;
      }
    const int nc = rigid ? 0 : contact.getNumContactForces(s);
    if (ground) {
      std::fill(ground->fz.begin(), ground->fz.end(), 0.0);
      ground->P = 0;
    }
    for (int k = 0; k < nc; ++k) {
      const SimTK::ContactForce& cf = contact.getContactForce(s, k);
      double sign = 1;
      const SimTK::MobilizedBodyIndex foot_body = robotSide(s, cf, sign);
      int i = 0;
      while (i < nf && feet[i].body != foot_body) ++i;
      if (i == nf) {  // a body's contact, not a foot's
        if (ground) bodyContact(s, cf, sign, foot_body, *ground);
        continue;
      }
      const Vec3 F = sign * cf.getForceOnSurface2()[1];
      m.foot_force.col(i) += Eigen::Vector3d(F[0], F[1], F[2]);
      m.foot_in_contact[i] = 1;
      const Vec3& p = cf.getContactPoint();
      m.foot_p_rel.col(i) = Eigen::Vector3d(p[0], p[1], p[2]);
    }

    // Per foot: material velocity at the contact point, and positions relative to the CoM.
    for (int i = 0; i < nf; ++i) {
      const SimTK::MobilizedBody& b = matter.getMobilizedBody(feet[i].body);
      const Vec3 p_i = p_foot(i);
      const Vec3 v_i = b.findStationVelocityInGround(s, b.findStationAtGroundPoint(s, p_i));
      const Vec3 r = p_i - p_c;
      m.foot_p_rel.col(i) = Eigen::Vector3d(r[0], r[1], r[2]);
      m.foot_v_rel.col(i) = Eigen::Vector3d(v_i[0] - v_c[0], v_i[1] - v_c[1], v_i[2] - v_c[2]);
    }
    m.f_g = -m.foot_force.rowwise().sum();
    contactTerms(s, p_c, m, F_bodies, gen);
  }

  // Whole-body contact: one ground force on a body that is not a foot's (outside the
  // measurement, the law and Π), added to its vertical force and to P_body = Σ (M·ω +
  // F·v_p), F and M the force and the moment about the contact point p that the contact
  // subsystem reports (sign: onto the robot), v_p the body's material velocity there.
  void bodyContact(const State& s, const SimTK::ContactForce& cf, double sign,
                   SimTK::MobilizedBodyIndex body, BodyGround& ground) const {
    const SimTK::MobilizedBody& b = sys_.matter().getMobilizedBody(body);
    const SpatialVec F = sign * cf.getForceOnSurface2();
    const Vec3& p = cf.getContactPoint();
    const Vec3 v = b.findStationVelocityInGround(s, b.findStationAtGroundPoint(s, p));
    ground.P += ~F[0] * b.getBodyAngularVelocity(s) + ~F[1] * v;
    ground.fz[body] += F[1][2];
  }
  // The robot's body of a contact with the ground, and the sign that turns the force the
  // subsystem reports (on surface 2) into the force on it: the ground half-space is
  // normally surface 1.
  SimTK::MobilizedBodyIndex robotSide(const State& s, const SimTK::ContactForce& cf,
                                      double& sign) const {
    const SimTK::ContactTrackerSubsystem& tracker = sys_.tracker;
    const SimTK::Contact& ct = tracker.getActiveContacts(s).getContactById(cf.getContactId());
    const SimTK::MobilizedBodyIndex b2 =
        tracker.getMobilizedBody(ct.getSurface2()).getMobilizedBodyIndex();
    sign = b2 == SimTK::GroundIndex ? -1.0 : 1.0;
    return b2 != SimTK::GroundIndex
               ? b2
               : tracker.getMobilizedBody(ct.getSurface1()).getMobilizedBodyIndex();
  }

  // p_c and v_c from the bodies' masses and mass-centre stations (as Simbody's
  // calcSystemMassCenterLocation/VelocityInGround, without their per-call set-up).
  void massCentre(const State& s, Vec3& p_c, Vec3& v_c) const {
    const SimTK::SimbodyMatterSubsystem& matter = sys_.matter();
    p_c = v_c = Vec3(0);
    for (const BodyMass& bm : sys_.bodies) {
      const SimTK::MobilizedBody& b = matter.getMobilizedBody(bm.body);
      const SimTK::Transform& X = b.getBodyTransform(s);
      const SimTK::SpatialVec& V = b.getBodyVelocity(s);
      const Vec3 r = X.R() * bm.com_B;
      p_c += bm.mass * (X.p() + r);
      v_c += bm.mass * (V[1] + V[0] % r);
    }
    p_c /= mass_;
    v_c /= mass_;
  }

  // h = Σ J_iᵀ F_i and J_cᵀ f_g = -Σ J_ciᵀ F_i from the per-foot forces and points of
  // `m` (the exact ones, or a GAF estimate's), each with one Jacobian-transpose product,
  // for the laws that read them (NaN for the others).
  void contactTerms(const State& s, const Vec3& p_c, control::Measurement& m,
                    SimTK::Vector_<SpatialVec>& F_bodies, SimTK::Vector& gen) const {
    if (!inputs_.h) {
      m.h_b.setConstant(kNaN);
      m.h_j.setConstant(kNaN);
    }
    if (!inputs_.JcT_fg) m.JcT_fg.setConstant(kNaN);
    if (!inputs_.h && !inputs_.JcT_fg) return;
    const SimTK::SimbodyMatterSubsystem& matter = sys_.matter();
    const auto& feet = sys_.feet;
    const int n = n_, nf = nf_, b0 = base_u_;
    // The contact forces as spatial forces at the body origins.
    F_bodies.setToZero();
    Eigen::Vector3d F_sum = Eigen::Vector3d::Zero();
    for (int i = 0; i < nf; ++i) {
      const SimTK::MobilizedBody& b = matter.getMobilizedBody(feet[i].body);
      const Vec3 p_i = p_c + Vec3(m.foot_p_rel(0, i), m.foot_p_rel(1, i), m.foot_p_rel(2, i));
      const Vec3 F(m.foot_force(0, i), m.foot_force(1, i), m.foot_force(2, i));
      F_bodies[feet[i].body] += SpatialVec((p_i - b.getBodyOriginLocation(s)) % F, F);
      F_sum += m.foot_force.col(i);
    }
    if (inputs_.h) {
      matter.multiplyBySystemJacobianTranspose(s, F_bodies, gen);
      for (int i = 0; i < 6; ++i) m.h_b[i] = gen[b0 + i];
      for (int k = 0; k < n; ++k) m.h_j[k] = gen[u_[k]];
    }
    if (!inputs_.JcT_fg) return;
    // J_cᵀ f_g = -Σ (J_i - J_com)ᵀ F_i, joint columns: subtract ΣF spread over the
    // bodies' mass centres in proportion to their mass (J_comᵀ ΣF), then apply Jᵀ.
    const Vec3 Fs(F_sum.x(), F_sum.y(), F_sum.z());
    for (const BodyMass& bm : sys_.bodies) {
      const Vec3 Fb = (bm.mass / m.mass) * Fs;
      // The mass centre's offset from the body origin, in Ground.
      const Vec3 r = matter.getMobilizedBody(bm.body).getBodyRotation(s) * bm.com_B;
      F_bodies[bm.body] -= SpatialVec(r % Fb, Fb);
    }
    matter.multiplyBySystemJacobianTranspose(s, F_bodies, gen);
    for (int k = 0; k < n; ++k) m.JcT_fg[k] = -gen[u_[k]];
  }

  // Evaluates the law and holds its torque; once per sample instant (a second call at
  // the same time, from the event handler after a driver already sampled, does nothing).
  void sample(State& s) const { sample(s, true); }
  // measure_reaction (rigid feet): store the reactions now, under the torque held until
  // now, as the ones the law reads (false at initialize: the stored estimate stays).
  void sample(State& s, bool measure_reaction) const {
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
        Vec3 p_c, v_c;
        massCentre(s, p_c, v_c);
        contactTerms(s, p_c, c.sensed, c.F_bodies, c.gen);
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

  void evaluateLaw(const control::Measurement& m, const control::LawState& ls,
                   control::Evaluation& e) const {
    if (opts_.evaluate_override)
      opts_.evaluate_override(opts_.law, m, ls, e);
    else if (entry_.builtin)
      control::evaluate(opts_.law, m, ls, e);
    else
      entry_.evaluate(opts_.law, m, ls, e);
  }

  const control::Measurement& seen(const State& s) const {
    return SimTK::Value<control::Measurement>::downcast(s.getDiscreteVariable(sub_, seen_));
  }

  void initialize(State& s) const {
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
  Eigen::Matrix3Xd staticReactions(const State& s) const {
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

  Ledger ledger(const State& s) const {
    const SimTK::Vector& z = s.getZ(sub_);
    Ledger l;
    for (std::size_t i = 0; i < kLedgerSize; ++i) l.*kLedgerTerms[i].member = z[z0_ + int(i)];
    return l;
  }
  Ledger ledgerRates(const State& s) const {
    // The integrands are written there.
    sys_.system.realize(s, rigid_ ? Stage::Acceleration : Stage::Dynamics);
    const SimTK::Vector& zdot = s.getZDot(sub_);
    Ledger l;
    for (std::size_t i = 0; i < kLedgerSize; ++i) l.*kLedgerTerms[i].member = zdot[z0_ + int(i)];
    return l;
  }
  double kappa(const State& s) const { return s.getZ(sub_)[z0_ + kKappa]; }

 private:
  const LeggedSystem sys_;
  HostOptions opts_;
  SimTK::SubsystemIndex sub_;
  const control::LawEntry& entry_;  ///< the law's row of the table (never moves)
  const control::LawInfo& info_;
  control::Inputs inputs_;  ///< what the law reads: the host measures no more
  const int n_, nf_;
  const double mass_;
  const bool rigid_;  ///< rigid feet: the contact forces are the foot Balls' reactions
  std::vector<double> stop_k_;  ///< each joint's stop stiffness [N m/rad]
  // Resolved in realizeModel.
  mutable std::vector<SimTK::UIndex> u_;
  mutable std::vector<SimTK::QIndex> q_;
  mutable int base_u_ = -1;
  mutable SimTK::Vector s_z_;
  // State indices, written once in realizeTopology.
  mutable SimTK::ZIndex z0_;
  mutable SimTK::DiscreteVariableIndex held_, held_t_, sensor_, seen_, reaction_;
  mutable SimTK::CacheEntryIndex cache_, exact_;
};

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
  if (sampled) sys.system.addEventHandler(new SampleHandler(impl_, rate));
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
