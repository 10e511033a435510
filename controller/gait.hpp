// A static crawl gait as a desired joint trajectory q_d(t), q̇_d(t) (controller/reference.hpp),
// for the paper's walking experiment (section IV) on any robot whose legs are three-joint
// legs with the standard joint axes.  Pure: Eigen only, no Simbody and no model types: the
// gait takes the leg geometry it needs (GaitGeometry; model/gait_geometry.hpp builds it from
// a morphology); evaluate() does not allocate.
//
// Method (everything in the body frame = the floating base's frame, for the walker the
// middle trunk segment's; every joint that is not a leg joint, for the walker the trunk
// joints, holds its posture value, so every leg mount is fixed in it):
//
//  - Neutral feet: the forward kinematics of the standing posture (footInBody).
//  - Each foot, relative to its neutral position, with stroke s_l = step_length, period T,
//    duty factor β and v = s_l/(β T):
//      stance (duration β T): x runs from +s_l/2 to -s_l/2 at constant speed -v; z = dz;
//      swing ((1-β) T): x is the cubic Hermite from -s_l/2 to +s_l/2 whose end velocities
//        are -v (the stance velocity, so x is C1 across touch-down and lift-off);
//        z = dz + step_height · sin²(π s), s = swing time / swing duration (C1 too);
//      y stays at its neutral value, offset by the sway (GaitParams::sway) when there
//      is one, the same for every foot.  dz = posture height - body_height (0 when
//      body_height is NaN).  The posture height is foot_radius - min_i z_i of the neutral
//      feet: the height of the body origin over the ground when the trunk is level and the
//      lowest foot touches it.
//    With the stance feet fixed on the ground the trunk therefore moves along its +x at
//    v = step_length/(duty_factor · period) (bodySpeed()); a foot advances by
//    step_length/duty_factor over the ground per cycle.
//  - Joint angles by closed-form inverse kinematics of the 3-joint leg (legIK), q̇_d by the
//    analytic leg Jacobian (q̇ = J⁻¹ ṗ), exactly the derivative of q_d.
//  - Fade-in: q_d = q_posture + S(t/ramp) (q_gait(t) - q_posture) with the smoothstep
//    S(u) = 3u² - 2u³ (C1: S'(0) = S'(1) = 0); q_d(0) is the posture exactly.  The gait's
//    own clock is τ = t - ramp: the first leg of the sequence lifts off at t = ramp.
//
// Leg order and phases (the lift-off phase φ_i in [0, 1) of cycle fraction τ/T):
//  - Legs are sorted into sides by the sign of their mount's y in the body frame, each
//    side from rear to front (mount x).
//  - Equal sides of m legs (every preset and withLegCount morphology): the wave gait of
//    McGhee & Frank, which has the best longitudinal static stability for a trunk moving at
//    constant speed: the left legs, rear to front, lift off at φ = k (1-β), k = 0..m-1, and
//    the right legs, rear to front, at φ = 1/2 + k (1-β).  Each leg lifts off as the one
//    behind it on the same side touches down.  Four legs: RL 0, FL 1-β, RR 1/2, FR 3/2-β
//    (the sequence RL, FL, RR, FR; with β = 0.8: 0, 0.2, 0.5, 0.7).  With β = 1 - 1/n it is
//    the regular crawl, the swings spaced by 1/n.
//  - Otherwise (unequal sides, or legs on the centre line): left legs rear to front then
//    right (and centre) legs rear to front, equally spaced, φ_j = j/n.
//  - Only one leg swings at a time iff (1-β) ≤ 1/n, i.e. duty_factor ≥ 1 - 1/n; with
//    duty_factor > 1 - 1/n every leg touches down before the next lifts off (all feet on the
//    ground in between).
//
// IK branch rule (legIK): in the mount frame the foot is Rz(ψ)·[ρ, 0, ζ] with
// ρ = L0 + L1 cos θ1 + L2 cos(θ1+θ2), ζ = -(L1 sin θ1 + L2 sin(θ1+θ2)).  The posture fixes
// the branch: the sign of ρ (foot outside or inside of the hip yaw axis), the sign of the
// knee angle (+ for 0) and, for ψ and θ1, the 2π-representative nearest the posture's
// angle.  This gives the posture back from its own feet for the arachnid (knees up, knee
// > 0) and the mammal (legs under, knee > 0) alike.
//
// Impossible gaits throw std::invalid_argument at construction: fewer than 4 legs (a static
// crawl keeps at least three feet on the ground while one swings); a leg whose joint axes
// are not the standard ones (hip yaw +z in the mount frame, hip pitch and knee +y in the
// parent link frame); parameters out of range (the message names the field and value); a
// foot path (neutral ± step_length/2, the swing bump, the body-height offset) outside the
// leg's workspace, through a singularity (straight knee, foot over the hip yaw axis) or
// beyond a joint limit (the message names the leg, and the joint).
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include <walker/controller/reference.hpp>

namespace walker::control {

struct GaitParams {
  double step_length = 0.04;   ///< stance stroke of a foot in the body frame [m], >= 0
  double step_height = 0.02;   ///< swing lift [m], >= 0
  double period = 2.0;         ///< cycle time [s], > 0
  double duty_factor = 0.8;    ///< stance fraction, 1 - 1/legs <= duty_factor < 1
  double body_height = std::numeric_limits<double>::quiet_NaN();  ///< [m]; NaN: posture's
  double ramp = 1.0;           ///< fade-in from the posture [s], >= 0
  /// Lateral body sway [m], >= 0 (0: none, the gait as before).  Wave gait only, with an
  /// all-feet-down phase between the sides' swings (duty_factor > 1 - 1/legs): every
  /// foot's body-frame y is offset by +sway while the left legs swing and by -sway while
  /// the right legs swing (the trunk leans away from the swinging side, so that the CoM
  /// leaves the edge of the support triangle), with half-cosine transitions (C1) in the
  /// all-feet-down phases.
  double sway = 0.0;
};

/// A rigid pose: x_parent = R x_child + p.
struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

/// One three-joint leg as the crawl sees it: a mount frame fixed in the body frame, then
/// hip yaw -> coxa, hip pitch -> femur, knee -> tibia.  At zero joint angles every link
/// frame has the mount frame's orientation and the links lie along its +x axis: the hip
/// pitch joint is at (L0, 0, 0) in the coxa frame, the knee at (L1, 0, 0) in the femur
/// frame, the foot sphere's centre at (L2, 0, 0) in the tibia frame.
struct GaitLeg {
  std::string name;                        ///< e.g. "RR"
  std::array<int, 3> joints{};             ///< hip yaw, hip pitch, knee: indices into q
  std::array<std::string, 3> joint_names;  ///< for messages
  Pose mount;                              ///< mount frame in the body frame, at the posture
  std::array<double, 3> length{};          ///< L0 (coxa), L1 (femur), L2 (tibia) [m], > 0
  /// Joint axes: hip yaw in the mount frame, hip pitch in the coxa frame, knee in the femur
  /// frame (the crawl needs +z, +y, +y; other axes are reported, not used).
  std::array<Eigen::Vector3d, 3> axis;
  std::array<double, 3> lower{}, upper{};  ///< joint limits [rad]
};

/// The geometry of a robot that the crawl needs.
struct GaitGeometry {
  std::string name;          ///< the robot's, for messages
  Eigen::VectorXd posture;   ///< every joint's standing value (its size is the joint count)
  double foot_radius = 0;    ///< [m]
  std::vector<GaitLeg> legs; ///< in the robot's foot order
};

/// Forward kinematics: the centre of leg `leg`'s foot sphere in the body frame for the
/// joint values q (size: the joint count; the leg's own three entries are used, every other
/// joint is at its posture value, so the mount is fixed).  General joint axes (Rodrigues
/// rotations), the chain of GaitLeg.  Throws std::invalid_argument for a bad leg index or
/// size of q.
Eigen::Vector3d footInBody(const GaitGeometry& g, int leg,
                           const Eigen::Ref<const Eigen::VectorXd>& q);

class CrawlGait final : public Reference {
 public:
  explicit CrawlGait(GaitGeometry geometry, GaitParams params = {});

  int jointCount() const override { return n_joints_; }
  void evaluate(double t, Eigen::Ref<Eigen::VectorXd> q_d,
                Eigen::Ref<Eigen::VectorXd> qdot_d) const override;

  const GaitParams& params() const { return p_; }
  int legCount() const { return static_cast<int>(legs_.size()); }
  const std::string& legName(int leg) const { return legs_.at(leg).name; }
  /// Trunk speed along body +x with the stance feet fixed: step_length/(duty·period).
  double bodySpeed() const { return v_; }
  /// Speed of a stance foot in the body frame (backward): the same v.
  double stanceSpeed() const { return v_; }
  /// Height of the body origin over the ground in the posture, and the gait's.
  double postureHeight() const { return h_posture_; }
  double bodyHeight() const { return h_posture_ - dz_; }
  /// The posture (every joint, the geometry's order).
  const Eigen::VectorXd& posture() const { return q0_; }

  /// The legs in swing order (indices into the geometry's legs).
  const std::vector<int>& sequence() const { return sequence_; }
  /// Lift-off phase of a leg, in [0, 1) of the cycle.
  double liftOffPhase(int leg) const { return legs_.at(leg).phase; }
  /// Whether the leg is in swing at time t in the gait's own timing (the ramp ignored:
  /// during the ramp the gait is being faded in).  Half-open: [lift-off, touch-down).
  bool inSwing(int leg, double t) const;
  /// Lift-off and touch-down times of every leg and the end of the ramp in [t0, t1],
  /// sorted.
  std::vector<double> switchingTimes(double t0, double t1) const;

  /// Neutral foot (the posture's, before the body-height offset), body frame.
  const Eigen::Vector3d& neutralFoot(int leg) const { return legs_.at(leg).neutral; }
  /// The gait's foot target and its velocity in the body frame at time t (not faded).
  void footTarget(int leg, double t, Eigen::Vector3d& p, Eigen::Vector3d& v) const;
  /// Inverse kinematics: hip yaw, hip pitch, knee reaching foot position p (body frame) in
  /// the posture's branch.  Throws std::domain_error, naming the leg, when unreachable.
  Eigen::Vector3d legIK(int leg, const Eigen::Vector3d& p_body) const;

 private:
  struct LegData {
    std::string name;
    std::array<int, 3> joints{};  // indices into q
    std::array<std::string, 3> joint_names;
    Eigen::Matrix3d R_bm;         // mount frame in the body frame
    Eigen::Vector3d p_bm;
    double L0 = 0, L1 = 0, L2 = 0;
    double rho_sign = 1, knee_sign = 1;
    Eigen::Vector3d q_posture;
    Eigen::Vector3d neutral;      // body frame
    double phase = 0;             // lift-off phase
    std::array<double, 3> lower{}, upper{};
  };
  // IK in the mount frame; false when unreachable (angles then clamped to the boundary).
  bool ik(const LegData& L, const Eigen::Vector3d& p_body, Eigen::Vector3d& q,
          double* c2_out = nullptr) const;
  void legJointRates(const LegData& L, const Eigen::Vector3d& q, const Eigen::Vector3d& v_body,
                     Eigen::Vector3d& qdot) const;
  void localFoot(const LegData& L, double tau, Eigen::Vector3d& dp, Eigen::Vector3d& dv) const;
  void validate(const std::string& who) const;

  GaitParams p_;
  int n_joints_ = 0;
  Eigen::VectorXd q0_;
  std::vector<LegData> legs_;
  std::vector<int> sequence_;
  double v_ = 0, dz_ = 0, h_posture_ = 0;
  double sway_window_ = 0;  // cycle fraction in which one side's legs swing (wave gait)
  double T_swing_ = 0, T_stance_ = 0;
};

}  // namespace walker::control
