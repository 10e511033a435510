#include <walker/controller/sensors.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace walker::control {

double quantize(double x, double resolution) { return std::round(x / resolution) * resolution; }

SensorState::SensorState(int n)
    : q_prev(Eigen::VectorXd::Zero(n)), qdot_filtered(Eigen::VectorXd::Zero(n)) {}

double lowPassPole(double cutoff_hz, double dt) { return std::exp(-2.0 * kPi * cutoff_hz * dt); }

void validate(const SensorParams& p) {
  auto bad = [](const char* field, double v, const char* expected) {
    throw std::invalid_argument(std::string("sensors.") + field + " = " + std::to_string(v) +
                                ": expected " + expected);
  };
  if (p.encoder_bits < 1 || p.encoder_bits > 31) bad("encoder_bits", p.encoder_bits, "1..31");
  if (!(p.velocity_cutoff_hz > 0)) bad("velocity_cutoff_hz", p.velocity_cutoff_hz, "> 0");
  if (!(p.pad_resolution > 0)) bad("pad_resolution", p.pad_resolution, "> 0");
  if (!(p.accel_cutoff_hz > 0)) bad("accel_cutoff_hz", p.accel_cutoff_hz, "> 0");
  if (!(p.stance_band >= 0)) bad("stance_band", p.stance_band, ">= 0");
}

namespace {

void requireFinite(const Measurement& m) {
  auto check = [](const auto& v, const char* field) {
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (!std::isfinite(v.data()[i]))
        throw std::invalid_argument(std::string("measurement.") + field + "[" +
                                    std::to_string(i) + "] = " + std::to_string(v.data()[i]) +
                                    ": expected a finite number");
  };
  check(m.q, "q");
  check(m.qdot, "qdot");
  check(m.v_c, "v_c");
  check(m.foot_force, "foot_force");
  check(m.foot_p_rel, "foot_p_rel");
  check(m.foot_v_rel, "foot_v_rel");
}

// The encoder estimate's per-foot forces: f_g shared by the stance feet S (those below
// `stance_top` relative to the CoM) so that the contact forces have no moment about the
// CoM, the statics of a walker that is not tumbling.  The vertical parts are the
// minimum-norm solution of Σ F_z,i = -f_g,z, Σ x_i F_z,i = 0, Σ y_i F_z,i = 0 (x, y of
// p_i - p_c); with fewer than three feet, or collinear ones, they are shared equally.  The
// horizontal parts are shared equally.  Allocation-free (fixed-size 3x3 algebra).
void distributeByStatics(const Measurement& exact, double stance_top, const Eigen::Vector3d& f_g,
                         Measurement& out) {
  const int nf = exact.footCount();
  out.foot_force.setZero();
  out.foot_in_contact.setZero();
  int stance = 0;
  Eigen::Matrix3d AAt = Eigen::Matrix3d::Zero();  // A = [1; x; y] over stance feet
  for (int i = 0; i < nf; ++i) {
    if (exact.foot_p_rel(2, i) > stance_top) continue;
    const Eigen::Vector3d a(1.0, exact.foot_p_rel(0, i), exact.foot_p_rel(1, i));
    AAt += a * a.transpose();
    out.foot_in_contact[i] = 1;
    ++stance;
  }
  if (stance == 0) return;
  const Eigen::Vector3d b(-f_g.z(), 0.0, 0.0);
  const bool solvable = stance >= 3 && std::abs(AAt.determinant()) > 1e-12 * AAt.squaredNorm();
  const Eigen::Vector3d lambda =
      solvable ? Eigen::Vector3d(AAt.ldlt().solve(b)) : Eigen::Vector3d::Zero();
  for (int i = 0; i < nf; ++i) {
    if (out.foot_in_contact[i] == 0) continue;
    const Eigen::Vector3d a(1.0, exact.foot_p_rel(0, i), exact.foot_p_rel(1, i));
    out.foot_force(0, i) = -f_g.x() / stance;
    out.foot_force(1, i) = -f_g.y() / stance;
    out.foot_force(2, i) = solvable ? a.dot(lambda) : -f_g.z() / stance;
  }
}

}  // namespace

void sense(const SensorParams& p, double dt, const Measurement& exact, SensorState& st,
           Measurement& out) {
  requireFinite(exact);
  out = exact;  // same sizes: copies without allocating
  // Encoders: quantised angles, rates by filtered differencing.
  if (p.encoders) {
    const double res = 2.0 * kPi / std::ldexp(1.0, p.encoder_bits);
    const double a = lowPassPole(p.velocity_cutoff_hz, dt);
    for (Eigen::Index k = 0; k < exact.q.size(); ++k) {
      const double q = quantize(exact.q[k], res);
      const double raw = st.started ? (q - st.q_prev[k]) / dt : 0.0;
      st.qdot_filtered[k] = st.started ? a * st.qdot_filtered[k] + (1 - a) * raw : 0.0;
      st.q_prev[k] = q;
      out.q[k] = q;
      out.qdot[k] = st.qdot_filtered[k];
    }
  }
  if (p.gaf == GafSource::exact) {
    st.started = true;
    return;
  }
  // Stance feet from kinematics: within stance_band of the lowest foot.
  const int nf = exact.footCount();
  double lowest = INFINITY;
  for (int i = 0; i < nf; ++i) lowest = std::min(lowest, exact.foot_p_rel(2, i));
  Eigen::Vector3d v_rel_sum = Eigen::Vector3d::Zero();
  int stance = 0;
  for (int i = 0; i < nf; ++i)
    if (exact.foot_p_rel(2, i) <= lowest + p.stance_band) {
      v_rel_sum += exact.foot_v_rel.col(i);
      ++stance;
    }
  // v̂_c = -mean(v_i - v_c) over stance feet assumed still; â_c filtered difference.
  const Eigen::Vector3d vc = stance > 0 ? Eigen::Vector3d(-v_rel_sum / stance) : exact.v_c;
  const double a = lowPassPole(p.accel_cutoff_hz, dt);
  if (st.started)
    st.ac_filtered = a * st.ac_filtered + (1 - a) * (vc - st.vc_prev) / dt;
  st.vc_prev = vc;
  st.started = true;
  out.v_c = vc;
  const Eigen::Vector3d f_g = -exact.mass * (st.ac_filtered + Eigen::Vector3d(0, 0, exact.g));
  out.f_g = f_g;
  out.foot_force.setZero();
  out.foot_in_contact.setZero();
  double pad_total = 0;
  if (p.gaf == GafSource::encoder) {
    distributeByStatics(exact, lowest + p.stance_band, f_g, out);
    return;
  }
  for (int i = 0; i < nf; ++i) {
    if (p.gaf == GafSource::pads) {
      // A pad reads the vertical force, quantised; it also tells contact.
      const double fz = std::max(0.0, quantize(exact.foot_force(2, i), p.pad_resolution));
      out.foot_force(2, i) = fz;
      pad_total += fz;
      out.foot_in_contact[i] = fz > 0 ? 1 : 0;
    } else {
      out.foot_force.col(i) = -f_g / stance;
      out.foot_in_contact[i] = 1;
    }
  }
  if (p.gaf == GafSource::pads) {
    // Horizontal GAF from the encoder estimate, shared by the feet the pads see.
    const double touching = out.foot_in_contact.sum();
    for (int i = 0; i < nf; ++i)
      if (out.foot_in_contact[i] > 0)
        for (int a2 = 0; a2 < 2; ++a2) out.foot_force(a2, i) = -f_g[a2] / touching;
    out.f_g = Eigen::Vector3d(touching > 0 ? f_g.x() : 0, touching > 0 ? f_g.y() : 0, -pad_total);
  }
}

}  // namespace walker::control
