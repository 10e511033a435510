// Sensor and estimator models of the realistic tier (docs/theory.md section 6), pure and
// allocation-free: a sensed Measurement is computed from the exact one, once per control
// sample, with the filters' state passed in and out (the host keeps it in the Simbody
// State as a discrete variable).
//
//  - Encoders: 12 bits per turn (resolution 2π/4096 rad); the joint rate by filtered
//    differencing, q̇ = LPF((q_k - q_{k-1}) / T), a first-order low-pass with cut-off f_v.
//  - Foot pressure pads: vertical force only, quantised to 0.7 kgf (6.87 N).
//  - GAF sources:
//      exact    the contact forces as simulated;
//      encoder  the paper's encoder-only estimate: v̂_c from stance-foot kinematics
//               (stance feet assumed still: v̂_c = -mean_{i in S}(v_i - v_c)), â_c by
//               filtered differentiation, f̂_g = -m(â_c + g e_z), shared equally by
//               the stance feet S;
//      pads     the vertical forces from the pads (per foot, quantised) with the
//               horizontal part of the encoder estimate.
//    Stance feet S are found from kinematics alone: the feet within `stance_band` of the
//    lowest one (no contact sensing is assumed for the encoder estimate).
//  The relative foot kinematics (p_i - p_c, v_i - v_c) are taken from the exact
//  measurement: they stand for the leg kinematics computed from the encoders and an
//  IMU, whose own errors are not modelled.
#pragma once

#include <Eigen/Core>
#include <string>

#include <walker/controller/measurement.hpp>
#include <walker/core/constants.hpp>
#include <walker/core/enum_names.hpp>

namespace walker::control {

enum class GafSource { exact, pads, encoder };
constexpr EnumNames<GafSource, 3> enumNames(GafSource) {
  return {"GAF source",
          {{{GafSource::exact, "exact"},
            {GafSource::pads, "pads"},
            {GafSource::encoder, "encoder"}}}};
}
inline const char* toString(GafSource s) { return enumToString(s); }
/// "exact", "pads", "encoder"; std::invalid_argument naming the value otherwise.
inline GafSource parseGafSource(const std::string& s) { return enumParse<GafSource>(s); }

/// round(x / resolution) · resolution; resolution > 0.
double quantize(double x, double resolution);

struct SensorParams {
  bool encoders = true;            ///< quantise q and differentiate it for q̇
  int encoder_bits = 12;           ///< per turn
  double velocity_cutoff_hz = 40;  ///< f_v of the rate filter
  GafSource gaf = GafSource::encoder;
  double pad_resolution = 0.7 * kGravity;  ///< [N]
  double accel_cutoff_hz = 5;      ///< cut-off of the CoM acceleration filter
  double stance_band = 0.001;      ///< [m]: about the static Hertz penetration
};

/// The filters' memory: previous quantised angles, filtered rates, previous v̂_c and
/// the filtered â_c.  Sized for n joints.
struct SensorState {
  SensorState() = default;
  explicit SensorState(int n);
  bool started = false;
  Eigen::VectorXd q_prev, qdot_filtered;
  Eigen::Vector3d vc_prev = Eigen::Vector3d::Zero(), ac_filtered = Eigen::Vector3d::Zero();
};

/// α = exp(-2π f T): the pole of a first-order low-pass discretised at step T.
double lowPassPole(double cutoff_hz, double dt);

/// One control sample: `sensed` = what the controller sees of `exact`; updates `state`.
/// dt is the control period [s].  `sensed` must be sized like `exact`; foot_force holds
/// the per-foot forces of the chosen GAF source (the host recomputes h_j and J_cᵀf_g
/// from them).  Throws std::invalid_argument for a non-finite exact measurement, naming
/// the field.
void sense(const SensorParams& p, double dt, const Measurement& exact, SensorState& state,
           Measurement& sensed);

/// Validates parameters; throws std::invalid_argument naming the field and value.
void validate(const SensorParams& p);

}  // namespace walker::control
