// The host's internals (ControllerHost::Impl, controller/simbody/host.hpp), shared by its
// files; not installed, not an API.  The host is one job a file:
//   host.cpp          the Simbody Force: state allocation (realizeTopology, realizeModel),
//                     calcForce, the caches, and ControllerHost's own functions
//   host_measure.cpp  the measurement (fillInto, O(n) operators), the contact terms and
//                     powers, the rigid feet's reactions
//   host_ledger.cpp   the ledger's integrands (the rate of every term) and law (36)'s κ policy
//   host_hold.cpp     sampled mode: the sample instants, the held torque, initialize
// The force is evaluated tens of thousands of times per simulated second: what runs on each
// evaluation is defined here in the class (inline, as it was in one file), and the members
// only one file calls are declared inline here and defined in that file, so that the
// compiler inlines them into their callers there as before.
#pragma once

#include <walker/controller/simbody/host.hpp>
#include <walker/core/constants.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

namespace walker::host {

namespace detail {

using SimTK::SpatialVec;
using SimTK::Vec3;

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
      : m(n, n_feet), eval(n), ground{std::vector<double>(n_bodies, 0.0), 0.0},
        sensed(n, n_feet), sensed_eval(n), F_bodies(n_bodies, SpatialVec(Vec3(0), Vec3(0))) {}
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

}  // namespace detail

// The names the host's files use (this header is theirs alone).
using SimTK::SpatialVec;
using SimTK::Stage;
using SimTK::State;
using SimTK::Vec3;
using detail::BodyGround;
using detail::HostCache;
using detail::kKappa;
using detail::kSlots;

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

  // The Force (host.cpp).
  void realizeTopology(State& s) const override;
  void realizeModel(State& s) const override;
  void calcForce(const State& s, SimTK::Vector_<SpatialVec>&, SimTK::Vector_<Vec3>&,
                 SimTK::Vector& mobility_forces) const override;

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
  SimTK::Real calcPotentialEnergy(const State&) const override { return 0; }

  // Rigid feet: the torque applied from the law's cache `c`, everything else (the law's
  // exact evaluation, the contact powers) from `x` (host_ledger.cpp).
  Powers powers(const State& s, const HostCache& c, const HostCache& x) const;

  // The ledger's integrands and law (36)'s κ policy (host_ledger.cpp).
  void realizeDynamics(const State& s) const override;
  void realizeAcceleration(const State& s) const override;
  inline void writeRates(const State& s, const HostCache& c, const HostCache& x) const;
  inline bool kappaCouldPay(const State& s, const HostCache& c) const;
  Ledger ledger(const State& s) const;
  Ledger ledgerRates(const State& s) const;
  double kappa(const State& s) const { return s.getZ(sub_)[z0_ + kKappa]; }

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

  // Rigid feet: the exact measurement and evaluation, with the reactions now (host.cpp).
  const HostCache& ensureExact(const State& s) const;
  // What the public accessors read: the exact one (rigid feet: realizing Acceleration).
  const HostCache& ensurePublic(const State& s) const;

  const Eigen::Matrix3Xd& storedReactions(const State& s) const {
    return SimTK::Value<Eigen::Matrix3Xd>::downcast(s.getDiscreteVariable(sub_, reaction_)).get();
  }
  const SimTK::Constraint::Ball& ball(int i) const {
    return SimTK::Constraint::Ball::downcast(sys_.matter().getConstraint(sys_.foot_constraints[i]));
  }

  // The measurement (host_measure.cpp).
  void reactions(const State& s, Eigen::Matrix3Xd& F) const;
  void evaluate(const State& s, HostCache& c) const;
  void fillInto(const State& s, control::Measurement& m, SimTK::Vector_<SpatialVec>& F_bodies,
                SimTK::Vector& gen, SimTK::Vector& Ms, const Eigen::Matrix3Xd* rigid,
                BodyGround* ground = nullptr) const;
  // The GAF estimate's contact terms of a sensed measurement (sample).
  void estimateContactTerms(const State& s, control::Measurement& m,
                            SimTK::Vector_<SpatialVec>& F_bodies, SimTK::Vector& gen) const;
  inline void bodyContact(const State& s, const GroundTouch& c, BodyGround& ground) const;
  inline void massCentre(const State& s, Vec3& p_c, Vec3& v_c) const;
  inline void contactTerms(const State& s, const Vec3& p_c, control::Measurement& m,
                           SimTK::Vector_<SpatialVec>& F_bodies, SimTK::Vector& gen) const;

  // Sampled mode (host_hold.cpp).
  // Evaluates the law and holds its torque; once per sample instant (a second call at
  // the same time, from the event handler after a driver already sampled, does nothing).
  void sample(State& s) const { sample(s, true); }
  void sample(State& s, bool measure_reaction) const;
  void initialize(State& s) const;
  Eigen::Matrix3Xd staticReactions(const State& s) const;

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
  // The feet's and the bodies' (sys_.bodies order) handles, resolved once in realizeModel:
  // a lookup by index costs a checked downcast on every call.
  mutable std::vector<const SimTK::MobilizedBody*> foot_mobods_, body_mobods_;
  mutable int base_u_ = -1;
  mutable SimTK::Vector s_z_;
  // State indices, written once in realizeTopology.
  mutable SimTK::ZIndex z0_;
  mutable SimTK::DiscreteVariableIndex held_, held_t_, sensor_, seen_, reaction_;
  mutable SimTK::CacheEntryIndex cache_, exact_;
};

namespace detail {
// Sampled mode's event handler (host_hold.cpp): samples at t_k = k / rate.
SimTK::ScheduledEventHandler* newSampleHandler(const ControllerHost::Impl* impl, double rate);
}  // namespace detail

}  // namespace walker::host
