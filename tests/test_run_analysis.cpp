// Tests of verification/report/run_analysis.cpp on synthetic trajectories whose answers are known:
// the stance figures per foot (touch-downs per stance phase, the fraction of each phase the
// foot carries load), tracking, peaks, distance walked and the end figures.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>

#include <walker/model/gait_geometry.hpp>
#include <walker/model/morphology.hpp>
#include <walker/verification/report/run_analysis.hpp>

using namespace walker;

namespace {

constexpr double kDt = 0.01;

// The arachnid's crawl with the default parameters: period 2 s, duty factor 0.8 (swing
// 0.4 s), ramp 1 s; the wave gait's lift-off phases RL 0, FL 0.2, RR 0.5, FR 0.7, so the
// touch-downs at or after the ramp's end are RL 1.4, 3.4, 5.4; FL 1.8, 3.8, 5.8;
// RR 2.4, 4.4; FR 2.8, 4.8 (s), and each stance phase lasts 1.6 s.
struct Walk {
  control::GaitGeometry geometry = model::gaitGeometry(model::preset("arachnid"));
  control::GaitParams params;
  control::CrawlGait gait{geometry, params};
  int leg(const std::string& name) const {
    for (int i = 0; i < gait.legCount(); ++i)
      if (gait.legName(i) == name) return i;
    BOOST_FAIL("no leg " << name);
    return -1;
  }
};

// Samples at t = (k + 1/2) dt, k < 600 (no sample within dt/2 of a switching time), to
// 5.995 s: each foot loaded (3 N) but in the schedule's swings; RR bounces once in every
// stance (off from 0.10 s to 0.15 s after its touch-down); FL lands 0.05 s early.
std::vector<sim::Sample> synthetic(const Walk& w) {
  const int n = static_cast<int>(w.geometry.posture.size());
  const int rr = w.leg("RR"), fl = w.leg("FL");
  const double swing = 0.4;
  std::vector<sim::Sample> out;
  for (int k = 0; k < 600; ++k) {
    sim::Sample s;
    s.t = (k + 0.5) * kDt;
    s.q.assign(n, 0.1);
    s.q_des.assign(n, s.t >= w.params.ramp ? 0.12 : 0.1);
    s.tau.assign(n, 0.0);
    s.tau_pss.assign(n, 0.0);
    s.foot_force.assign(3 * w.gait.legCount(), 0.0);
    for (int leg = 0; leg < w.gait.legCount(); ++leg) {
      bool loaded = s.t < w.params.ramp || !w.gait.inSwing(leg, s.t);
      const double since_liftoff =
          std::fmod(s.t - w.params.ramp - w.gait.liftOffPhase(leg) * w.params.period + 10 * 2.0,
                    w.params.period);  // time since the last scheduled lift-off
      if (leg == rr && s.t >= w.params.ramp && since_liftoff >= swing + 0.10 &&
          since_liftoff < swing + 0.15)
        loaded = false;
      if (leg == fl && s.t >= w.params.ramp && since_liftoff >= swing - 0.05 &&
          since_liftoff < swing)
        loaded = true;
      s.foot_force[3 * leg + 2] = loaded ? 3.0 : 0.0;
    }
    s.com[0] = 0.02 * s.t;
    s.com[1] = -0.001 * s.t;
    s.trunk_pos[2] = 0.1 - (s.t > 2 && s.t < 2.1 ? 0.01 : 0.0);
    s.trunk_rpy[1] = s.t > 3 && s.t < 3.02 ? -0.05 : 0.0;
    out.push_back(s);
  }
  out[300].tau[5] = -0.7;
  out[301].tau_pss[2] = 0.2;
  return out;
}

}  // namespace

BOOST_AUTO_TEST_CASE(touchdowns_and_load_per_stance_phase) {
  const Walk w;
  const std::vector<verify::FootStance> st = verify::stanceContacts(synthetic(w), w.gait, 0);
  BOOST_TEST_REQUIRE(st.size() == 4u);
  const verify::FootStance& rl = st[w.leg("RL")];
  const verify::FootStance& fl = st[w.leg("FL")];
  const verify::FootStance& rr = st[w.leg("RR")];
  const verify::FootStance& fr = st[w.leg("FR")];
  // Clean touch-downs: one per phase, loaded throughout (the last RL and FL phases, from
  // 5.4 and 5.8 s, are cut by the end of the run but count).
  BOOST_TEST(rl.phases == 3);
  BOOST_TEST(rl.touchdowns_per_phase == 1.0);
  BOOST_TEST(rl.loaded_fraction == 1.0);
  BOOST_TEST(fr.phases == 2);
  BOOST_TEST(fr.touchdowns_per_phase == 1.0);
  BOOST_TEST(fr.loaded_fraction == 1.0);
  // RR bounces: two touch-downs per phase, off 5 of each phase's 160 samples.
  BOOST_TEST(rr.phases == 2);
  BOOST_TEST(rr.touchdowns_per_phase == 2.0);
  BOOST_TEST(rr.loaded_fraction == 155.0 / 160.0);
  // FL lands 0.05 s early, in the second half of its swing: one touch-down, for the stance
  // it begins.
  BOOST_TEST(fl.phases == 3);
  BOOST_TEST(fl.touchdowns_per_phase == 1.0);
  BOOST_TEST(fl.loaded_fraction == 1.0);
  BOOST_TEST(rr.leg == "RR");
}

BOOST_AUTO_TEST_CASE(a_foot_that_never_lands_carries_no_load) {
  const Walk w;
  std::vector<sim::Sample> samples = synthetic(w);
  const int fr = w.leg("FR");
  for (sim::Sample& s : samples)
    if (s.t >= 2.4) s.foot_force[3 * fr + 2] = 0;  // lifts off at 2.4 s and stays up
  const std::vector<verify::FootStance> st = verify::stanceContacts(samples, w.gait, 0);
  BOOST_TEST(st[fr].phases == 2);
  BOOST_TEST(st[fr].touchdowns_per_phase == 0.0);
  BOOST_TEST(st[fr].loaded_fraction == 0.0);
  // A threshold above the load: no foot carries any.
  for (const verify::FootStance& f : verify::stanceContacts(samples, w.gait, 5.0))
    BOOST_TEST(f.loaded_fraction == 0.0);
}

BOOST_AUTO_TEST_CASE(no_stance_phase_before_the_first_touchdown) {
  const Walk w;
  std::vector<sim::Sample> samples = synthetic(w);
  samples.resize(140);  // to 1.395 s: RL in its first swing, no touch-down yet
  for (const verify::FootStance& f : verify::stanceContacts(samples, w.gait, 0)) {
    BOOST_TEST(f.phases == 0);
    BOOST_TEST(std::isnan(f.touchdowns_per_phase));
    BOOST_TEST(std::isnan(f.loaded_fraction));
  }
}

BOOST_AUTO_TEST_CASE(tracking_peaks_distance_and_end_figures) {
  const Walk w;
  const std::vector<sim::Sample> samples = synthetic(w);
  const verify::RunAnalysis a =
      verify::analyseRun(samples, 6.0, 5.995, verify::WalkingOptions{w.geometry, w.params, 0});
  BOOST_TEST(a.z_start == 0.1);
  BOOST_TEST(a.z_end == 0.1);
  BOOST_TEST(a.z_range_late == 0.0);  // the dip at 2 s is before the second half
  BOOST_TEST(a.foot_fz_end.size() == 4u);
  BOOST_TEST(a.feet_in_contact_end == 0);  // not set by the synthetic samples
  BOOST_TEST_REQUIRE(a.walking.has_value());
  const verify::WalkingAnalysis& wa = *a.walking;
  BOOST_TEST_REQUIRE(wa.tracking_rms.size() == 4u);
  for (double rms : wa.tracking_rms) BOOST_TEST(rms == 0.02, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(wa.peak_tau == 0.7);
  BOOST_TEST(wa.peak_joint == 5);
  BOOST_TEST(wa.peak_tau_pss == 0.2);
  BOOST_TEST(wa.max_tilt == 0.05);
  BOOST_TEST(wa.lowest_trunk == 0.09, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(wa.dx == 0.02 * (5.995 - 0.005), boost::test_tools::tolerance(1e-12));
  BOOST_TEST(wa.dy == -0.001 * (5.995 - 0.005), boost::test_tools::tolerance(1e-12));
  BOOST_TEST(wa.speed == wa.dx / 5.995);
  BOOST_TEST(wa.stance.size() == 4u);
  // Without a gait: no walking figures.
  BOOST_TEST(!verify::analyseRun(samples, 6.0, 5.995).walking.has_value());
}
