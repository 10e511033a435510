#include <walker/controller/gait.hpp>

#include <walker/core/constants.hpp>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace walker::control {

namespace {

Eigen::Matrix3d rot(const Eigen::Vector3d& axis, double angle) {
  Eigen::Vector3d a = axis;
  const double n = a.norm();
  if (n > 0) a /= n;
  return Eigen::AngleAxisd(angle, a).toRotationMatrix();
}

std::string num(double x) {
  std::ostringstream s;
  s.precision(10);
  s << x;
  return s.str();
}

std::string vecText(const Eigen::Vector3d& v) {
  return "(" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + ")";
}

/// The 2π-representative of a nearest to ref.
double nearest(double a, double ref) {
  return a + 2 * kPi * std::round((ref - a) / (2 * kPi));
}

bool isAxis(const Eigen::Vector3d& a, double x, double y, double z) {
  const double n = a.norm();
  if (!(n > 0)) return false;
  return (a / n - Eigen::Vector3d(x, y, z)).norm() < 1e-12;
}

/// Smoothstep on [0, 1] and its derivative.
void smoothstep(double u, double& s, double& ds) {
  if (u <= 0) { s = 0; ds = 0; return; }
  if (u >= 1) { s = 1; ds = 0; return; }
  s = u * u * (3 - 2 * u);
  ds = 6 * u * (1 - u);
}

}  // namespace

// ------------------------------------------------------------------------------------------
// Forward kinematics

Eigen::Vector3d footInBody(const GaitGeometry& g, int leg,
                           const Eigen::Ref<const Eigen::VectorXd>& q) {
  const int n_legs = static_cast<int>(g.legs.size());
  if (leg < 0 || leg >= n_legs)
    throw std::invalid_argument("footInBody: leg index " + std::to_string(leg) +
                                " out of range (the geometry has " +
                                std::to_string(n_legs) + " legs)");
  if (q.size() != g.posture.size())
    throw std::invalid_argument("footInBody: q has " + std::to_string(q.size()) +
                                " entries, the robot " + std::to_string(g.posture.size()) +
                                " joints");
  const GaitLeg& L = g.legs[leg];
  // Mount frame in the body frame, then hip yaw -> coxa, hip pitch -> femur, knee -> tibia.
  Eigen::Matrix3d R = L.mount.R;
  Eigen::Vector3d p = L.mount.p;
  for (int j = 0; j < 3; ++j) {
    R = R * rot(L.axis[j], q[L.joints[j]]);
    p = p + R * Eigen::Vector3d(L.length[j], 0, 0);
  }
  return p;
}

// ------------------------------------------------------------------------------------------
// Construction

CrawlGait::CrawlGait(GaitGeometry geometry, GaitParams params) : p_(params) {
  const GaitGeometry& m = geometry;
  const int n = static_cast<int>(m.legs.size());
  n_joints_ = static_cast<int>(m.posture.size());
  const std::string who = "CrawlGait(" + m.name + "): ";
  if (n < 4)
    throw std::invalid_argument(
        who + "a static crawl keeps at least three feet on the ground while one leg swings, "
              "so it needs at least 4 legs; the robot has " + std::to_string(n));
  std::vector<int> owner(n_joints_, -1);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 3; ++j) {
      const int k = m.legs[i].joints[j];
      if (k < 0 || k >= n_joints_)
        throw std::invalid_argument(who + "leg " + m.legs[i].name + ": joint index " +
                                    std::to_string(k) + " out of range (the posture has " +
                                    std::to_string(n_joints_) + " joints)");
      if (owner[k] >= 0)
        throw std::invalid_argument(who + "joint " + m.legs[i].joint_names[j] +
                                    " belongs to two legs, " + m.legs[owner[k]].name + " and " +
                                    m.legs[i].name);
      owner[k] = i;
    }

  // Parameters.
  auto bad = [&](const char* field, double value, const std::string& why) {
    return std::invalid_argument(who + "GaitParams." + field + " = " + num(value) + ": " + why);
  };
  if (!std::isfinite(p_.step_length) || p_.step_length < 0)
    throw bad("step_length", p_.step_length, "must be finite and >= 0 [m]");
  if (!std::isfinite(p_.step_height) || p_.step_height < 0)
    throw bad("step_height", p_.step_height, "must be finite and >= 0 [m]");
  // A cycle of at least 0.1 s: a swing of (1 - duty)·period, 25 ms at the default duty,
  // is already faster than a servo leg moves; below it the feet's reference rates grow as
  // 1/period and the integrator crawls (1e-9 s simulated 0.04 s in two minutes).  At most
  // 1e4 s, the longest run.
  if (!std::isfinite(p_.period) || p_.period < 0.1 || p_.period > 1e4)
    throw bad("period", p_.period, "must be in [0.1, 1e4] s");
  if (p_.step_length > 1) throw bad("step_length", p_.step_length, "must be <= 1 m");
  if (p_.step_height > 1) throw bad("step_height", p_.step_height, "must be <= 1 m");
  if (!std::isfinite(p_.ramp) || p_.ramp < 0)
    throw bad("ramp", p_.ramp, "must be finite and >= 0 [s]");
  const double duty_min = 1.0 - 1.0 / n;
  if (!std::isfinite(p_.duty_factor) || p_.duty_factor >= 1 ||
      p_.duty_factor < duty_min - 1e-12)
    throw bad("duty_factor", p_.duty_factor,
              "a crawl of " + std::to_string(n) +
                  " legs swings one leg at a time, which needs 1 - 1/" + std::to_string(n) +
                  " = " + num(duty_min) + " <= duty_factor < 1");
  if (!std::isfinite(p_.sway) || p_.sway < 0)
    throw bad("sway", p_.sway, "must be finite and >= 0 [m]");
  if (!std::isnan(p_.body_height) && (!std::isfinite(p_.body_height) || p_.body_height <= 0))
    throw bad("body_height", p_.body_height, "must be NaN (keep the posture's) or finite and > 0 [m]");

  const double beta = p_.duty_factor;
  T_stance_ = beta * p_.period;
  T_swing_ = (1 - beta) * p_.period;
  v_ = p_.step_length / T_stance_;

  q0_ = m.posture;

  // Legs: standard axes, mount pose in the body frame, neutral foot.
  legs_.resize(n);
  for (int i = 0; i < n; ++i) {
    const GaitLeg& leg = m.legs[i];
    LegData& L = legs_[i];
    L.name = leg.name;
    L.joints = leg.joints;
    L.joint_names = leg.joint_names;
    const bool standard[3] = {isAxis(leg.axis[0], 0, 0, 1), isAxis(leg.axis[1], 0, 1, 0),
                              isAxis(leg.axis[2], 0, 1, 0)};
    for (int j = 0; j < 3; ++j)
      if (!standard[j])
        throw std::invalid_argument(
            who + "leg " + leg.name + ", joint " + leg.joint_names[j] + ": axis " +
            vecText(leg.axis[j]) + " is not the standard one (" +
            (j == 0 ? "+z in the mount frame" : "+y in the parent link frame") +
            "); the crawl's closed-form inverse kinematics needs hip yaw about z, hip pitch "
            "and knee about y");
    L.R_bm = leg.mount.R;
    L.p_bm = leg.mount.p;
    L.L0 = leg.length[0];
    L.L1 = leg.length[1];
    L.L2 = leg.length[2];
    for (int j = 0; j < 3; ++j) {
      L.q_posture[j] = q0_[leg.joints[j]];
      L.lower[j] = leg.lower[j];
      L.upper[j] = leg.upper[j];
    }
    const double th1 = L.q_posture[1], th2 = L.q_posture[2];
    const double rho = L.L0 + L.L1 * std::cos(th1) + L.L2 * std::cos(th1 + th2);
    L.rho_sign = rho < 0 ? -1 : 1;
    L.knee_sign = th2 < 0 ? -1 : 1;
    L.neutral = footInBody(m, i, q0_);
  }

  // Body height.
  double z_min = legs_[0].neutral.z();
  for (const LegData& L : legs_) z_min = std::min(z_min, L.neutral.z());
  h_posture_ = m.foot_radius - z_min;
  dz_ = std::isnan(p_.body_height) ? 0.0 : h_posture_ - p_.body_height;

  // Sequence and phases.
  std::vector<int> left, right, centre;
  for (int i = 0; i < n; ++i) {
    const double y = legs_[i].p_bm.y();
    (y > 1e-9 ? left : y < -1e-9 ? right : centre).push_back(i);
  }
  auto rearToFront = [&](std::vector<int>& s) {
    std::stable_sort(s.begin(), s.end(),
                     [&](int a, int b) { return legs_[a].p_bm.x() < legs_[b].p_bm.x(); });
  };
  rearToFront(left);
  rearToFront(right);
  rearToFront(centre);
  sequence_ = left;
  if (centre.empty() && left.size() == right.size()) {
    // Wave gait: each side rear to front, lift-off as the leg behind touches down; the
    // right side half a cycle later.
    for (std::size_t k = 0; k < left.size(); ++k) {
      legs_[left[k]].phase = k * (1 - beta);
      legs_[right[k]].phase = 0.5 + k * (1 - beta);
    }
    sequence_.insert(sequence_.end(), right.begin(), right.end());
    sway_window_ = static_cast<double>(left.size()) * (1 - beta);
    if (p_.sway > 0 && sway_window_ > 0.5 - 1e-9)
      throw bad("sway", p_.sway,
                "the sway moves the trunk while all feet are down, between the two sides' "
                "swings; with duty_factor " + num(beta) + " there is no such phase (needs "
                "duty_factor > 1 - 1/" + std::to_string(n) + ")");
  } else {
    if (p_.sway > 0)
      throw bad("sway", p_.sway, "the sway needs the wave gait (equal left and right sides)");
    std::vector<int> rest = right;
    rest.insert(rest.end(), centre.begin(), centre.end());
    rearToFront(rest);
    sequence_.insert(sequence_.end(), rest.begin(), rest.end());
    for (int j = 0; j < n; ++j) legs_[sequence_[j]].phase = static_cast<double>(j) / n;
  }

  validate(who);
}

void CrawlGait::validate(const std::string& who) const {
  // Sample every foot's whole cycle densely, including the phase switches.
  constexpr int kSamples = 4000;
  const double beta = p_.duty_factor;
  for (std::size_t i = 0; i < legs_.size(); ++i) {
    const LegData& L = legs_[i];
    for (int k = 0; k <= kSamples + 1; ++k) {
      // The leg's own phase (0 = lift-off, 1 - β = touch-down) and the cycle's.
      const double local = k <= kSamples ? static_cast<double>(k) / kSamples : 1 - beta;
      const double phase = std::fmod(local + L.phase, 1.0);
      const double tau = (local + L.phase) * p_.period;
      Eigen::Vector3d dp, dv;
      localFoot(L, tau, dp, dv);
      const Eigen::Vector3d target = L.neutral + dp;
      Eigen::Vector3d q;
      double c2 = 0;
      auto where = [&] { return
          "leg " + L.name + ": the foot target " + vecText(target) +
          " m (body frame; neutral " + vecText(L.neutral) + ", step_length " +
          num(p_.step_length) + ", step_height " + num(p_.step_height) + ", body height " +
          num(bodyHeight()) + ") at cycle phase " + num(phase) + " (" +
          (local < 1 - beta ? "swing" : "stance") + ", " + num(local) + " after lift-off)"; };
      if (!ik(L, target, q, &c2))
        throw std::invalid_argument(who + where() +
                                    " is outside the leg's workspace (hip pitch to foot "
                                    "distance must lie in [|L1-L2|, L1+L2] = [" +
                                    num(std::abs(L.L1 - L.L2)) + ", " + num(L.L1 + L.L2) +
                                    "] m)");
      if (std::abs(c2) > 1 - 1e-8)
        throw std::invalid_argument(who + where() +
                                    " puts the knee straight or folded (singular)");
      const Eigen::Vector3d pm = L.R_bm.transpose() * (target - L.p_bm);
      if (std::hypot(pm.x(), pm.y()) < 1e-6)
        throw std::invalid_argument(who + where() +
                                    " lies on the hip yaw axis (singular)");
      for (int j = 0; j < 3; ++j)
        if (q[j] < L.lower[j] || q[j] > L.upper[j])
          throw std::invalid_argument(who + where() + " needs " + L.joint_names[j] + " = " + num(q[j]) +
                                      " rad, outside its limits [" + num(L.lower[j]) + ", " +
                                      num(L.upper[j]) + "]");
    }
  }
}

// ------------------------------------------------------------------------------------------
// Foot trajectory, IK, Jacobian

void CrawlGait::localFoot(const LegData& L, double tau, Eigen::Vector3d& dp,
                          Eigen::Vector3d& dv) const {
  double ph = tau / p_.period - L.phase;
  ph -= std::floor(ph);
  const double half = 0.5 * p_.step_length;
  const double swing_fraction = 1 - p_.duty_factor;
  dp.setZero();
  dv.setZero();
  dp.z() = dz_;
  if (ph < swing_fraction) {
    const double s = ph / swing_fraction;
    const double Ts = T_swing_;
    // Cubic Hermite from -half to +half, end slopes (per unit s) -v Ts.
    const double m = -v_ * Ts;
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
                 h11 = s3 - s2;
    const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s,
                 d11 = 3 * s2 - 2 * s;
    dp.x() = -half * h00 + m * h10 + half * h01 + m * h11;
    dv.x() = (-half * d00 + m * d10 + half * d01 + m * d11) / Ts;
    const double sn = std::sin(kPi * s);
    dp.z() += p_.step_height * sn * sn;
    dv.z() = p_.step_height * kPi * std::sin(2 * kPi * s) / Ts;
  } else {
    const double since = (ph - swing_fraction) * p_.period;
    dp.x() = half - v_ * since;
    dv.x() = -v_;
  }
  if (p_.sway > 0) {
    // Cycle fraction c: left legs swing in [0, w), right legs in [0.5, 0.5 + w); the
    // offset is +sway, then -sway, with half-cosine transitions in [w, 0.5) and
    // [0.5 + w, 1).
    double c = tau / p_.period;
    c -= std::floor(c);
    const double w = sway_window_, gap = 0.5 - w;
    double y = 1, dy = 0;
    auto blend = [&](double u, double from) {  // from -> -from over u in [0, 1)
      y = from * std::cos(kPi * u);
      dy = -from * kPi * std::sin(kPi * u) / (gap * p_.period);
    };
    if (c >= w && c < 0.5) blend((c - w) / gap, 1);
    else if (c >= 0.5 && c < 0.5 + w) y = -1;
    else if (c >= 0.5 + w) blend((c - 0.5 - w) / gap, -1);
    dp.y() += p_.sway * y;
    dv.y() += p_.sway * dy;
  }
}

bool CrawlGait::ik(const LegData& L, const Eigen::Vector3d& p_body, Eigen::Vector3d& q,
                   double* c2_out) const {
  const Eigen::Vector3d pm = L.R_bm.transpose() * (p_body - L.p_bm);
  const double sg = L.rho_sign;
  const double psi = nearest(std::atan2(sg * pm.y(), sg * pm.x()), L.q_posture[0]);
  const double rho = sg * std::hypot(pm.x(), pm.y());
  const double u = rho - L.L0, w = -pm.z();
  double c2 = (u * u + w * w - L.L1 * L.L1 - L.L2 * L.L2) / (2 * L.L1 * L.L2);
  if (c2_out) *c2_out = c2;
  const bool ok = std::abs(c2) <= 1;
  c2 = std::clamp(c2, -1.0, 1.0);
  const double th2 = L.knee_sign * std::acos(c2);
  const double th1 = nearest(
      std::atan2(w, u) - std::atan2(L.L2 * std::sin(th2), L.L1 + L.L2 * std::cos(th2)),
      L.q_posture[1]);
  q = Eigen::Vector3d(psi, th1, th2);
  return ok;
}

void CrawlGait::legJointRates(const LegData& L, const Eigen::Vector3d& q,
                              const Eigen::Vector3d& v_body, Eigen::Vector3d& qdot) const {
  const double c0 = std::cos(q[0]), s0 = std::sin(q[0]);
  const double c1 = std::cos(q[1]), s1 = std::sin(q[1]);
  const double c12 = std::cos(q[1] + q[2]), s12 = std::sin(q[1] + q[2]);
  const double rho = L.L0 + L.L1 * c1 + L.L2 * c12;
  // In the mount frame: p = Rz(ψ) [ρ, 0, ζ], ζ = -(L1 s1 + L2 s12).
  const double drho1 = -(L.L1 * s1 + L.L2 * s12), dzeta1 = -(L.L1 * c1 + L.L2 * c12);
  const double drho2 = -L.L2 * s12, dzeta2 = -L.L2 * c12;
  Eigen::Matrix3d J;
  J << -rho * s0, drho1 * c0, drho2 * c0,
        rho * c0, drho1 * s0, drho2 * s0,
        0.0,      dzeta1,     dzeta2;
  const Eigen::Vector3d vm = L.R_bm.transpose() * v_body;
  qdot = J.inverse() * vm;
}

Eigen::Vector3d CrawlGait::legIK(int leg, const Eigen::Vector3d& p_body) const {
  const LegData& L = legs_.at(leg);
  Eigen::Vector3d q;
  if (!ik(L, p_body, q))
    throw std::domain_error("CrawlGait::legIK: leg " + L.name + ": foot position " +
                            vecText(p_body) + " (body frame) is out of reach");
  return q;
}

void CrawlGait::footTarget(int leg, double t, Eigen::Vector3d& p, Eigen::Vector3d& v) const {
  const LegData& L = legs_.at(leg);
  Eigen::Vector3d dp;
  localFoot(L, t - p_.ramp, dp, v);
  p = L.neutral + dp;
}

bool CrawlGait::inSwing(int leg, double t) const {
  double ph = (t - p_.ramp) / p_.period - legs_.at(leg).phase;
  ph -= std::floor(ph);
  return ph < 1 - p_.duty_factor;
}

std::vector<double> CrawlGait::switchingTimes(double t0, double t1) const {
  std::vector<double> out;
  if (p_.ramp >= t0 && p_.ramp <= t1) out.push_back(p_.ramp);
  for (const LegData& L : legs_)
    for (double offset : {0.0, 1 - p_.duty_factor}) {
      // t = ramp + (phase + offset + k) T
      const double base = p_.ramp + (L.phase + offset) * p_.period;
      for (double k = std::ceil((t0 - base) / p_.period); base + k * p_.period <= t1; k += 1)
        out.push_back(base + k * p_.period);
    }
  std::sort(out.begin(), out.end());
  return out;
}

// ------------------------------------------------------------------------------------------
// Evaluation

void CrawlGait::evaluate(double t, Eigen::Ref<Eigen::VectorXd> q_d,
                         Eigen::Ref<Eigen::VectorXd> qdot_d) const {
  if (q_d.size() != n_joints_ || qdot_d.size() != n_joints_)
    throw std::invalid_argument("CrawlGait::evaluate: q_d and qdot_d need " +
                                std::to_string(n_joints_) + " entries");
  double s = 1, ds = 0;
  if (p_.ramp > 0) {
    smoothstep(t / p_.ramp, s, ds);
    ds /= p_.ramp;
  }
  q_d = q0_;
  qdot_d.setZero();
  if (s == 0) return;
  const double tau = t - p_.ramp;
  for (const LegData& L : legs_) {
    Eigen::Vector3d dp, dv, q, qdot;
    localFoot(L, tau, dp, dv);
    ik(L, L.neutral + dp, q);
    legJointRates(L, q, dv, qdot);
    const Eigen::Vector3d diff = q - L.q_posture;
    for (int j = 0; j < 3; ++j) {
      q_d[L.joints[j]] = L.q_posture[j] + s * diff[j];
      qdot_d[L.joints[j]] = ds * diff[j] + s * qdot[j];
    }
  }
}

}  // namespace walker::control
