// verification/checks/gas.cpp on constructed trajectories whose answer is known: exponential
// convergence at a given rate and time, a limit cycle of given amplitude and frequency, an
// offset at rest, joints that chatter at rest, drift, flight, energy pumped in; and the
// bounds themselves (a verifier that judged convergence against looser bounds would call
// the slow trajectory converged).
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <functional>
#include <vector>

#include <walker/core/constants.hpp>
#include <walker/verification/checks/gas.hpp>

using namespace walker;

namespace {

constexpr double kDt = 0.01;

/// n samples 10 ms apart; `f` sets each from its time.  By default a robot at rest on its
/// feet at the set point: KE 0, V 0, |e| 0, |u| 0, the trunk at 0.1 m, four feet down.
std::vector<sim::Sample> trajectory(int n, const std::function<void(sim::Sample&)>& f) {
  std::vector<sim::Sample> v(n);
  for (int i = 0; i < n; ++i) {
    sim::Sample& s = v[i];
    s.t = kDt * i;
    s.trunk_pos[2] = 0.1;
    s.feet_in_contact = 4;
    f(s);
  }
  return v;
}

verify::GasOptions options() {
  verify::GasOptions o;
  o.e_tol = 0.02;
  o.u_tol = 0.05;
  o.robot_energy = 1.0;  // rest: KE below 1e-4 J
  return o;
}

}  // namespace

BOOST_AUTO_TEST_CASE(exponential_convergence_at_a_known_rate_and_time) {
  // |e| = 0.1 e^{-3 t}: inside 0.02 from t = ln(5)/3 = 0.5365 s; V = 0.5 e^{-6 t} + ... with
  // V(T) its last value, so the fitted decay rate of V - V(T) is 6 /s.
  const auto s = trajectory(500, [](sim::Sample& x) {
    x.e_inf = 0.1 * std::exp(-3 * x.t);
    x.u_norm = 0.2 * std::exp(-3 * x.t);
    x.kinetic_energy = 0.25 * std::exp(-6 * x.t);
    x.spring_energy = 0.25 * std::exp(-6 * x.t);
  });
  const verify::GasResult g = verify::analyseGas(s, options());
  BOOST_TEST(g.converged);
  BOOST_TEST(g.time == 0.54, boost::test_tools::tolerance(1e-9));  // the first sample inside
  BOOST_TEST(g.decay_rate == 6.0, boost::test_tools::tolerance(1e-3));
  BOOST_TEST(g.at_rest);
  BOOST_TEST(g.causeName().empty());
}

BOOST_AUTO_TEST_CASE(the_bounds_decide_convergence) {
  // |e| falls to 0.05 and stays: converged under bounds of 0.06, not under the suite's 0.02
  // (a verifier 100 times looser would say "converged").
  const auto s = trajectory(300, [](sim::Sample& x) { x.e_inf = 0.05 + 0.05 * std::exp(-5 * x.t); });
  BOOST_TEST(!verify::analyseGas(s, options()).converged);
  verify::GasOptions loose = options();
  loose.e_tol = 0.06;
  BOOST_TEST(verify::analyseGas(s, loose).converged);
  // A regulation law must also bring |u| down; a tracking law is judged on |e| alone.
  const auto moving = trajectory(300, [](sim::Sample& x) { x.u_norm = 0.2; });
  BOOST_TEST(!verify::analyseGas(moving, options()).converged);
  verify::GasOptions tracking = options();
  tracking.tracking = true;
  BOOST_TEST(verify::analyseGas(moving, tracking).converged);
}

BOOST_AUTO_TEST_CASE(a_limit_cycle_of_known_amplitude_and_frequency) {
  // The trunk height 0.1 + 0.002 sin(2π 4 t), KE oscillating well above rest: a 4 Hz cycle of
  // 2 mm amplitude (half the peak-to-peak over the final window).
  const auto s = trajectory(500, [](sim::Sample& x) {
    x.trunk_pos[2] = 0.1 + 0.002 * std::sin(2 * kPi * 4 * x.t + 0.3);
    x.kinetic_energy = 0.01 * (1 + std::cos(2 * kPi * 8 * x.t));
    x.e_inf = 0.05;
  });
  const verify::GasResult g = verify::analyseGas(s, options());
  BOOST_TEST(!g.converged);
  BOOST_TEST(g.limit_cycle);
  BOOST_TEST(g.cycle_frequency == 4.0, boost::test_tools::tolerance(0.05));
  BOOST_TEST(g.cycle_amplitude == 0.002, boost::test_tools::tolerance(0.02));
  BOOST_TEST(g.causeName() == "limit cycle");
}

BOOST_AUTO_TEST_CASE(an_offset_at_rest_and_chatter_at_rest) {
  const auto offset = trajectory(300, [](sim::Sample& x) { x.e_inf = 0.04; });
  const verify::GasResult a = verify::analyseGas(offset, options());
  BOOST_TEST(a.at_rest);
  BOOST_TEST(a.causeName() == "offset at rest");
  const auto chatter = trajectory(300, [](sim::Sample& x) { x.u_norm = 0.2; });
  BOOST_TEST(verify::analyseGas(chatter, options()).causeName() == "joints chatter at rest");
}

BOOST_AUTO_TEST_CASE(drift_growth_flight_and_pumping) {
  // Still moving: KE 0.01 J, V falling slowly.
  const auto drift = trajectory(300, [](sim::Sample& x) {
    x.e_inf = 0.05;
    x.kinetic_energy = 0.01;
    x.spring_energy = 0.5 - 0.01 * x.t;
  });
  BOOST_TEST(verify::analyseGas(drift, options()).causeName() == "still moving");
  // Energy grows: V doubles.
  const auto grows = trajectory(300, [](sim::Sample& x) {
    x.e_inf = 0.05;
    x.kinetic_energy = 0.01;
    x.spring_energy = 0.1 + 0.1 * x.t / 3;
  });
  BOOST_TEST(verify::analyseGas(grows, options()).causeName() == "energy grows");
  // Flight: no foot down in the final window.
  const auto flight = trajectory(300, [](sim::Sample& x) {
    x.e_inf = 0.05;
    x.kinetic_energy = 0.01;
    if (x.t > 2.5) x.feet_in_contact = 0;
  });
  BOOST_TEST(verify::analyseGas(flight, options()).causeName() == "flight");
  // Pumped: W_rot feeds 1 J in while the motion goes on, for a law whose balance has it.
  const auto pumped = trajectory(300, [](sim::Sample& x) {
    x.e_inf = 0.05;
    x.kinetic_energy = 0.01;
    x.ledger.W_rot = x.t / 3;
  });
  verify::GasOptions rot = options();
  rot.W_rot_applies = true;
  const verify::GasResult p = verify::analyseGas(pumped, rot);
  BOOST_TEST(p.causeName() == "pumped by W_rot");
  BOOST_TEST(p.W_rot_rate == 1.0 / 3, boost::test_tools::tolerance(1e-6));
  // The same W_rot is no cause for a law whose balance has none.
  BOOST_TEST(verify::analyseGas(pumped, options()).causeName() != "pumped by W_rot");
}

BOOST_AUTO_TEST_CASE(the_cause_names_its_numbers_and_the_largest_pumping_term) {
  // An offset at rest of 0.04 rad against the bound 0.02, in its words.
  const auto offset = trajectory(300, [](sim::Sample& x) { x.e_inf = 0.04; });
  const verify::GasResult a = verify::analyseGas(offset, options());
  BOOST_TEST(!a.converged);
  BOOST_TEST(a.e_inf_end == 0.04);
  BOOST_TEST(a.cause.find("|e|inf = 0.04 rad (bound 0.02)") != std::string::npos, a.cause);
  // The limit cycle's words: 1.99 mm (the sampled peaks of the 2 mm sine) at 4.04 Hz (8 mean
  // crossings over the final window's 0.99 s).
  const auto cycle = trajectory(500, [](sim::Sample& x) {
    x.trunk_pos[2] = 0.1 + 0.002 * std::sin(2 * kPi * 4 * x.t + 0.3);
    x.kinetic_energy = 0.01 * (1 + std::cos(2 * kPi * 8 * x.t));
    x.e_inf = 0.05;
  });
  const verify::GasResult c = verify::analyseGas(cycle, options());
  BOOST_TEST(c.cause.find("1.99 mm amplitude at 4.04 Hz") != std::string::npos, c.cause);
  // Π_hold 0.3 J and Π_eps 0.2 J fed in while the motion went on: the larger is the cause,
  // with its joules and its mean power over the 2.99 s.
  const auto pumped = trajectory(300, [](sim::Sample& x) {
    x.e_inf = 0.05;
    x.kinetic_energy = 0.01;
    x.ledger.Pi_hold = 0.1 * x.t;
    x.ledger.Pi_eps = 0.2 * x.t / 2.99;
  });
  const verify::GasResult p = verify::analyseGas(pumped, options());
  BOOST_TEST(p.causeName() == "pumped by Pi_hold");
  BOOST_TEST(p.cause.find("0.299 J in 2.99 s (0.1 W)") != std::string::npos, p.cause);
  const auto eps = trajectory(300, [](sim::Sample& x) {
    x.e_inf = 0.05;
    x.kinetic_energy = 0.01;
    x.ledger.Pi_eps = 0.2 * x.t / 2.99;
  });
  BOOST_TEST(verify::analyseGas(eps, options()).causeName() == "pumped by Pi_eps");
  // Below the rest threshold (1e-4 J) a pumping term is no cause.
  const auto little = trajectory(300, [](sim::Sample& x) {
    x.e_inf = 0.05;
    x.kinetic_energy = 0.01;
    x.ledger.Pi_hold = 5e-5 * x.t / 2.99;
  });
  BOOST_TEST(verify::analyseGas(little, options()).causeName() == "still moving");
}

BOOST_AUTO_TEST_CASE(each_bound_alone_keeps_a_trajectory_out) {
  // |e| just inside (0.0199) with |u| just outside (0.0501), and the reverse: neither has
  // converged; both just inside has, from the first sample.
  const auto u_out = trajectory(100, [](sim::Sample& x) { x.e_inf = 0.0199; x.u_norm = 0.0501; });
  const auto e_out = trajectory(100, [](sim::Sample& x) { x.e_inf = 0.0201; x.u_norm = 0.0499; });
  const auto both = trajectory(100, [](sim::Sample& x) { x.e_inf = 0.0199; x.u_norm = 0.0499; });
  BOOST_TEST(!verify::analyseGas(u_out, options()).converged);
  BOOST_TEST(!verify::analyseGas(e_out, options()).converged);
  const verify::GasResult g = verify::analyseGas(both, options());
  BOOST_TEST(g.converged);
  BOOST_TEST(g.time == 0.0);
  // Leaving the bounds at the last sample undoes it.
  auto late = both;
  late.back().e_inf = 0.03;
  BOOST_TEST(!verify::analyseGas(late, options()).converged);
}

// What the tests above leave out: the time is the start of the last stay inside the bounds
// (not the first entry); the final window's KE and mean V̇; no decay rate when V does not
// fall; the rest threshold scaling with m g h; the window's length deciding rest; an
// earlier flight named after the cause; and fewer than two samples refused.
BOOST_AUTO_TEST_CASE(the_last_stay_the_window_the_rest_scale_and_earlier_flight) {
  // Inside from 0.5 s, out at [1.0, 1.2) s, inside again from 1.2 s to the end.
  const auto reentry = trajectory(300, [](sim::Sample& x) {
    x.e_inf = x.t < 0.5 ? 0.1 : x.t >= 1.0 - 1e-9 && x.t < 1.2 - 1e-9 ? 0.05 : 0.01;
  });
  const verify::GasResult r = verify::analyseGas(reentry, options());
  BOOST_TEST(r.converged);
  BOOST_TEST(r.time == 1.2, boost::test_tools::tolerance(1e-9));

  // V = KE + ½eᵀK_P e falling linearly at 0.01 W, KE 0.002 + 0.001 sin: over the final
  // window (the last 20 % of 2.99 s, from the first sample at or after 2.392 s: 2.40 s),
  // V̇ = -0.01 W and the largest KE is the sine's peak near 0.003 J.
  const auto linear = trajectory(300, [](sim::Sample& x) {
    x.e_inf = 0.05;
    x.kinetic_energy = 0.002 + 0.001 * std::sin(2 * kPi * 2 * x.t);
    x.spring_energy = 0.5 - 0.01 * x.t - x.kinetic_energy;
  });
  const verify::GasResult l = verify::analyseGas(linear, options());
  BOOST_TEST(l.final_vdot == -0.01, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(l.final_ke <= 0.003);
  BOOST_TEST(l.final_ke > 0.003 * (1 - 3e-3));  // the sampled peak
  BOOST_TEST(!l.at_rest);
  BOOST_TEST(l.cause.find("V falling at 0.01 W") != std::string::npos, l.cause);

  // V constant: no decay to fit.
  const auto flat = trajectory(100, [](sim::Sample& x) { x.spring_energy = 0.3; x.e_inf = 0.05; });
  BOOST_TEST(std::isnan(verify::analyseGas(flat, options()).decay_rate));

  // KE 5e-5 J is rest for a 1 J robot (below 1e-4 m g h), not for a 0.1 J one.
  const auto slow = trajectory(300, [](sim::Sample& x) { x.kinetic_energy = 5e-5; x.e_inf = 0.05; });
  BOOST_TEST(verify::analyseGas(slow, options()).at_rest);
  verify::GasOptions light = options();
  light.robot_energy = 0.1;
  BOOST_TEST(!verify::analyseGas(slow, light).at_rest);

  // Moving (KE 0.01 J) until 2 s, still after: at rest over the last 20 % (from 2.4 s), not
  // over the last half (from 1.5 s).
  const auto stops = trajectory(300, [](sim::Sample& x) {
    x.kinetic_energy = x.t < 2.0 ? 0.01 : 0;
    x.e_inf = 0.05;
  });
  BOOST_TEST(verify::analyseGas(stops, options()).at_rest);
  verify::GasOptions half = options();
  half.window = 0.5;
  BOOST_TEST(!verify::analyseGas(stops, half).at_rest);

  // Airborne between 0.5 and 0.7 s, then on its feet and at an offset: the cause is the
  // offset, and says it flew earlier.  A walker that starts in the air (dropped) has not
  // flown until it touched down.
  const auto hopped = trajectory(300, [](sim::Sample& x) {
    x.e_inf = 0.04;
    if (x.t > 0.5 && x.t < 0.7) x.feet_in_contact = 0;
  });
  const verify::GasResult h = verify::analyseGas(hopped, options());
  BOOST_TEST(h.causeName() == "offset at rest");
  BOOST_TEST(h.cause.find("(it was airborne earlier)") != std::string::npos, h.cause);
  const auto dropped = trajectory(300, [](sim::Sample& x) {
    x.e_inf = 0.04;
    if (x.t < 0.2) x.feet_in_contact = 0;
  });
  BOOST_TEST(verify::analyseGas(dropped, options()).cause.find("airborne") == std::string::npos);

  BOOST_CHECK_THROW(verify::analyseGas(trajectory(1, [](sim::Sample&) {}), options()), std::invalid_argument);
  BOOST_CHECK_THROW(verify::analyseGas({}, options()), std::invalid_argument);
}
