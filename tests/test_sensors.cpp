// Tests of controller/sensors.cpp: the quantiser, the pad model, the filtered
// differentiator on known signals, the GAF estimates, and bad input.
#include <boost/test/unit_test.hpp>

#include <cmath>

#include <walker/controller/sensors.hpp>

using namespace walker::control;

namespace {

// A standing walker's exact measurement: 4 feet 6 cm below the CoM, each carrying m g / 4.
Measurement standing(int n = 14) {
  Measurement m(n, 4);
  m.mass = 1.2;
  const double x[4] = {-0.06, 0.06, 0.06, -0.06}, y[4] = {-0.1, -0.1, 0.1, 0.1};
  for (int i = 0; i < 4; ++i) {
    m.foot_p_rel.col(i) = Eigen::Vector3d(x[i], y[i], -0.06);
    m.foot_force.col(i) = Eigen::Vector3d(0.01 * i, -0.02, m.mass * m.g / 4);
    m.foot_in_contact[i] = 1;
  }
  m.f_g = -m.foot_force.rowwise().sum();
  return m;
}

}  // namespace

BOOST_AUTO_TEST_CASE(quantiser_rounds_to_the_resolution) {
  const double res = 2 * M_PI / 4096;
  BOOST_TEST(quantize(0.0, res) == 0.0);
  BOOST_TEST(quantize(0.4 * res, res) == 0.0);
  BOOST_TEST(quantize(0.6 * res, res) == res);
  BOOST_TEST(quantize(-0.6 * res, res) == -res);
  for (double x = -3; x < 3; x += 0.0137) {
    const double q = quantize(x, res);
    BOOST_TEST(std::abs(q - x) <= 0.5 * res + 1e-15);
    BOOST_TEST(std::abs(std::remainder(q, res)) < 1e-12);
  }
}

BOOST_AUTO_TEST_CASE(encoder_angles_are_12_bit_and_rates_follow_a_ramp) {
  SensorParams p;
  p.gaf = GafSource::exact;
  const double dt = 1e-3, w = 0.7;  // rad/s
  Measurement exact(14, 4), seen(14, 4);
  SensorState st(14);
  double sum = 0, lo = 1e9, hi = -1e9;
  int count = 0;
  for (int k = 0; k <= 2000; ++k) {
    exact.q.setConstant(0.3 + w * k * dt);
    sense(p, dt, exact, st, seen);
    const double res = 2 * M_PI / 4096;
    BOOST_TEST(std::abs(seen.q[0] - exact.q[0]) <= 0.5 * res + 1e-12);
    if (k >= 1000) sum += seen.qdot[3], ++count, lo = std::min(lo, seen.qdot[3]), hi = std::max(hi, seen.qdot[3]);
  }
  // After the filter's transient the mean rate of a ramp is its slope (the quantised
  // angle's differences average to it exactly over whole steps); the ripple is what a
  // 12-bit encoder differenced at 1 kHz gives: one step res/dt = 1.5 rad/s, filtered.
  BOOST_TEST(std::abs(sum / count - w) < 0.01 * w);
  BOOST_TEST(hi - lo > 0.1);            // the quantisation ripple is there ...
  BOOST_TEST(hi - lo < 2 * M_PI / 4096 / dt);  // ... and smaller than one raw step
}

BOOST_AUTO_TEST_CASE(filtered_differentiator_on_a_sinusoid) {
  // Unquantised (64-bit "encoder" with 31 bits is fine enough), the filtered difference of
  // sin(ωt) is the derivative through a first-order low-pass: gain 1/sqrt(1+(ω/ωc)²).
  SensorParams p;
  p.gaf = GafSource::exact;
  p.encoder_bits = 31;
  p.velocity_cutoff_hz = 20;
  const double dt = 1e-4, f = 2.0, w = 2 * M_PI * f, wc = 2 * M_PI * p.velocity_cutoff_hz;
  Measurement exact(1, 0), seen(1, 0);
  SensorState st(1);
  double peak = 0;
  for (int k = 0; k <= 20000; ++k) {
    const double t = k * dt;
    exact.q[0] = std::sin(w * t);
    sense(p, dt, exact, st, seen);
    if (t > 1.0) peak = std::max(peak, std::abs(seen.qdot[0]));
  }
  const double expected = w / std::sqrt(1 + (w / wc) * (w / wc));
  BOOST_TEST(std::abs(peak - expected) < 0.01 * expected);
}

BOOST_AUTO_TEST_CASE(pads_read_vertical_force_in_0_7_kgf_steps) {
  SensorParams p;
  p.gaf = GafSource::pads;
  p.encoders = false;
  const Measurement exact = standing();
  Measurement seen = exact;
  SensorState st(14);
  sense(p, 1e-3, exact, st, seen);
  const double res = 0.7 * 9.81;
  for (int i = 0; i < 4; ++i) {
    BOOST_TEST(std::abs(std::remainder(seen.foot_force(2, i), res)) < 1e-9);
    BOOST_TEST(std::abs(seen.foot_force(2, i) - exact.foot_force(2, i)) <= 0.5 * res);
  }
  BOOST_TEST(seen.f_g.z() == -seen.foot_force.row(2).sum());
  // 2.94 N per foot is below half a step: each pad reads 0 (the paper's pads cannot
  // weigh this robot's feet one by one).
  BOOST_TEST(seen.foot_force(2, 0) == 0.0);
}

BOOST_AUTO_TEST_CASE(encoder_gaf_estimate_of_a_standing_walker_is_minus_m_g) {
  SensorParams p;
  p.gaf = GafSource::encoder;
  Measurement exact = standing(), seen = exact;
  SensorState st(14);
  for (int k = 0; k < 100; ++k) sense(p, 1e-3, exact, st, seen);
  BOOST_TEST(std::abs(seen.f_g.z() + exact.mass * exact.g) < 1e-12);
  BOOST_TEST(seen.f_g.head<2>().norm() < 1e-12);
  // A symmetric stance: statics shares the weight equally.
  for (int i = 0; i < 4; ++i) BOOST_TEST(std::abs(seen.foot_force(2, i) - exact.mass * exact.g / 4) < 1e-12);
  // A CoM accelerating at 1 m/s² along x (feet moving back relative to it): f_g,x → -m.
  for (int k = 0; k < 2000; ++k) {
    for (int i = 0; i < 4; ++i) exact.foot_v_rel(0, i) = -1.0 * k * 1e-3;
    sense(p, 1e-3, exact, st, seen);
  }
  BOOST_TEST(std::abs(seen.v_c.x() - 1.999) < 1e-9);
  BOOST_TEST(std::abs(seen.f_g.x() + exact.mass * 1.0) < 1e-6);
}

BOOST_AUTO_TEST_CASE(swing_feet_are_not_stance_feet) {
  SensorParams p;
  p.gaf = GafSource::encoder;
  Measurement exact = standing(), seen = exact;
  exact.foot_p_rel(2, 1) += 0.02;  // FR lifted 2 cm
  exact.foot_v_rel(0, 1) = 5.0;    // and swinging fast: it must not enter v̂_c
  SensorState st(14);
  sense(p, 1e-3, exact, st, seen);
  BOOST_TEST(seen.v_c.norm() < 1e-12);
  BOOST_TEST(seen.foot_force(2, 1) == 0.0);
  // The three stance feet carry m g with no moment about the CoM; here the CoM lies on
  // the RR-FL diagonal, so statics puts the weight on those two feet, half each.
  double fz = 0, mx = 0, my = 0;
  for (int i = 0; i < 4; ++i) {
    fz += seen.foot_force(2, i);
    mx += exact.foot_p_rel(1, i) * seen.foot_force(2, i);
    my += exact.foot_p_rel(0, i) * seen.foot_force(2, i);
  }
  const double W = exact.mass * exact.g;
  BOOST_TEST(std::abs(fz - W) < 1e-12);
  BOOST_TEST(std::abs(mx) < 1e-12);
  BOOST_TEST(std::abs(my) < 1e-12);
  BOOST_TEST(std::abs(seen.foot_force(2, 0) - W / 2) < 1e-12);  // RR
  BOOST_TEST(std::abs(seen.foot_force(2, 2) - W / 2) < 1e-12);  // FL
  BOOST_TEST(std::abs(seen.foot_force(2, 3)) < 1e-12);          // RL
}

BOOST_AUTO_TEST_CASE(non_finite_measurement_is_named) {
  SensorParams p;
  Measurement exact = standing(), seen = exact;
  exact.qdot[5] = NAN;
  SensorState st(14);
  try {
    sense(p, 1e-3, exact, st, seen);
    BOOST_FAIL("accepted NaN");
  } catch (const std::invalid_argument& e) {
    BOOST_TEST(std::string(e.what()).find("measurement.qdot[5]") != std::string::npos, e.what());
  }
  p.velocity_cutoff_hz = -1;
  BOOST_CHECK_THROW(validate(p), std::invalid_argument);
}
