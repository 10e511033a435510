// Tests of the host (controller/simbody/host*.cpp): the measurement filled from the State
// against dense references (calcM, calcStationJacobian: they live only here), the identities
// of docs/theory.md section 2, every law's torque against the paper's matrix form, and the
// modes.
#include <boost/test/unit_test.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include <walker/controller/simbody/host.hpp>
#include <walker/verification/simulation/simulation.hpp>

using namespace walker;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace {

Vector3d toEigen(const SimTK::Vec3& v) { return Vector3d(v[0], v[1], v[2]); }

// A hosted model whose States are random near-stance configurations with contacts.
struct Fixture {
  explicit Fixture(const std::string& preset, host::HostOptions ho = {})
      : morph(model::preset(preset)), model(morph) {
    const int n = morph.jointCount();
    if (ho.law.gains.K_P.size() == 0) {
      ho.law.id = control::LawId::pd;
      ho.law.gains = control::Gains::defaults(n);
    }
    host = std::make_unique<host::ControllerHost>(model.legged(), ho);
    model.finalize();
  }

  // Joint angles ±0.05 rad off the posture, base tilted ±3°, pressed 0..2 mm into the
  // ground, random speeds: some feet touch, some do not, all contact forces differ.
  SimTK::State randomState(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1, 1);
    SimTK::State s = model.standingState();
    std::vector<double> q = model.posture();
    for (double& x : q) x += 0.05 * u(rng);
    model.setPose(s, q, 0.05 * u(rng), 0.05 * u(rng), M_PI * u(rng), 0, 0.001 * (1 + u(rng)));
    for (int i = 0; i < s.getNU(); ++i) s.updU()[i] = 0.3 * u(rng);
    host->initialize(s);
    model.system().realize(s, SimTK::Stage::Acceleration);
    return s;
  }

  model::Morphology morph;
  model::WalkerModel model;
  std::unique_ptr<host::ControllerHost> host;
};

// Dense reference quantities at a State, computed from calcM, calcStationJacobian and
// the contact subsystem directly.
struct Dense {
  Dense(const Fixture& f, const SimTK::State& s) {
    const auto& mm = f.model.matter();
    const int nu = s.getNU();
    SimTK::Matrix Ms;
    mm.calcM(s, Ms);
    M = MatrixXd(nu, nu);
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nu; ++j) M(i, j) = Ms(i, j);
    u = VectorXd(nu);
    for (int i = 0; i < nu; ++i) u[i] = s.getU()[i];
    mass = mm.calcSystemMass(s);
    // CoM Jacobian: mass-weighted station Jacobians of the bodies' mass centres.
    J_com = MatrixXd::Zero(3, nu);
    for (SimTK::MobilizedBodyIndex b(1); b < mm.getNumBodies(); ++b) {
      const auto& mb = mm.getMobilizedBody(b);
      J_com +=
          (mb.getBodyMass(s) / mass) * stationJacobian(mm, s, b, mb.getBodyMassCenterStation(s));
    }
    p_c = toEigen(mm.calcSystemMassCenterLocationInGround(s));
    h = VectorXd::Zero(nu);
    JcT = VectorXd::Zero(nu);
    F_sum.setZero();
    BOOST_REQUIRE(f.model.groundContact());
    for (const host::SphereContact& c : f.model.groundContact()->contacts(s)) {
      BOOST_REQUIRE(c.body != SimTK::GroundIndex);
      const Vector3d F = toEigen(c.force);
      const auto& foot = mm.getMobilizedBody(c.body);
      const SimTK::Vec3 station = foot.findStationAtGroundPoint(s, c.point);
      const MatrixXd J = stationJacobian(mm, s, c.body, station);
      const Vector3d v = J * u;
      const Vector3d r = toEigen(c.point) - p_c;
      h += J.transpose() * F;
      JcT -= (J - J_com).transpose() * F;
      F_sum += F;
      P_c += F.dot(v);
      P_rel += F.dot(v - J_com * u);
      moment += r.cross(F);
      ++contacts;
    }
    P_rot = u.segment<3>(f.model.baseU()).dot(moment);
  }

  static MatrixXd stationJacobian(const SimTK::SimbodyMatterSubsystem& mm, const SimTK::State& s,
                                  SimTK::MobilizedBodyIndex b, const SimTK::Vec3& station) {
    SimTK::RowVector_<SimTK::Vec3> JS;
    mm.calcStationJacobian(s, b, station, JS);
    MatrixXd J(3, JS.size());
    for (int i = 0; i < JS.size(); ++i)
      for (int a = 0; a < 3; ++a) J(a, i) = JS[i][a];
    return J;
  }

  MatrixXd M, J_com;
  VectorXd u, h, JcT;
  Vector3d p_c, F_sum = Vector3d::Zero(), moment = Vector3d::Zero();
  double mass = 0, P_c = 0, P_rel = 0, P_rot = 0;
  int contacts = 0;
};

double relErr(const VectorXd& a, const VectorXd& b) {
  return (a - b).norm() / std::max(1e-300, b.norm());
}

}  // namespace

BOOST_AUTO_TEST_CASE(measurement_identities_and_dense_reference) {
  for (const char* preset : {"mammal", "arachnid"}) {
    host::HostOptions all;
    all.law.id = control::LawId::pd;
    all.law.gains = control::Gains::defaults(model::preset(preset).jointCount());
    all.measure_everything = true;
    Fixture f(preset, all);
    const int n = f.model.jointCount(), b0 = f.model.baseU();
    const auto& joints = f.model.joints();
    const std::uint64_t seed = 2024;
    std::mt19937_64 rng(seed);
    int with_contact = 0;
    for (int trial = 0; trial < 12; ++trial) {
      const SimTK::State s = f.randomState(rng);
      const control::Measurement& m = f.host->measurement(s);
      const Dense d(f, s);
      BOOST_TEST_INFO(preset << " seed " << seed << " trial " << trial << ", " << d.contacts
                             << " contacts");
      with_contact += d.contacts > 0;
      const double g = model::kGravity;
      // u_bᵀG_b + q̇ᵀG_j = m g ż_c
      const double vz = (d.J_com * d.u)[2];
      BOOST_TEST(std::abs(m.ubG() + m.qdot.dot(m.G_j) - d.mass * g * vz) <=
                 1e-12 * std::max(1.0, d.mass * g * std::abs(vz)) * 10);
      // G = g M s_z (dense) and equals minus Simbody's gravity (tested in
      // test_walker_model); joint and base parts.
      for (int k = 0; k < n; ++k)
        BOOST_TEST(std::abs(m.G_j[k] - g * d.M(int(joints[k].u), b0 + 5)) <= 1e-12 * d.mass * g);
      for (int i = 0; i < 6; ++i)
        BOOST_TEST(std::abs(m.G_b[i] - g * d.M(b0 + i, b0 + 5)) <= 1e-12 * d.mass * g);
      // h and J_cᵀ f_g against the dense station Jacobians.
      VectorXd h_j(n), JcT(n), dh_j(n), dJcT(n);
      for (int k = 0; k < n; ++k) {
        h_j[k] = m.h_j[k];
        JcT[k] = m.JcT_fg[k];
        dh_j[k] = d.h[int(joints[k].u)];
        dJcT[k] = d.JcT[int(joints[k].u)];
      }
      if (d.contacts > 0) {
        BOOST_TEST(relErr(h_j, dh_j) < 1e-10);
        BOOST_TEST(relErr(JcT, dJcT) < 1e-10);
        BOOST_TEST(relErr(VectorXd(m.h_b), VectorXd(d.h.segment<6>(b0))) < 1e-10);
        BOOST_TEST(relErr(VectorXd(m.f_g), VectorXd(-d.F_sum)) < 1e-12);
      }
      // uᵀh = Σ F_i·v_i, and q̇ᵀJ_cᵀf_g = P_rot - P_rel.
      const double scale = 1e-10 * std::max(1.0, std::abs(d.P_c) + std::abs(d.P_rel));
      BOOST_TEST(std::abs(m.ubh() + m.qdot.dot(m.h_j) - d.P_c) <= scale);
      BOOST_TEST(std::abs(m.qdot.dot(m.JcT_fg) - (d.P_rot - d.P_rel)) <= scale);
      // The host's ledger powers agree with the dense ones.
      const host::Powers p = f.host->powers(s);
      BOOST_TEST(std::abs(p.P_c - d.P_c) <= scale);
      BOOST_TEST(std::abs(p.P_rel - d.P_rel) <= scale);
      BOOST_TEST(std::abs(p.P_rot - d.P_rot) <= scale);
      // v_c and m.
      BOOST_TEST((m.v_c - d.J_com * d.u).norm() <= 1e-12 * std::max(1.0, m.v_c.norm()));
      BOOST_TEST(m.mass == d.mass);
    }
    BOOST_TEST(with_contact >= 6);  // the identities were exercised with contact forces
  }
}

// Every law's torque against the paper's matrix form, evaluated here with dense M and
// Jacobians: M_jb g S_s, q̇_bᵀM_bb g S_s, J_cjᵀf_p, q̇_bᵀJ_cbᵀf_p, J_cᵀf_g, m g ż_c.
BOOST_AUTO_TEST_CASE(law_torques_match_paper_matrix_form) {
  const double budget = 1.5;
  for (control::LawId id : control::allLaws()) {
    host::HostOptions ho;
    ho.law.id = id;
    const int n = 14;
    ho.law.gains = control::Gains::defaults(n);
    if (id == control::LawId::eq36) ho.law.pss.budget = budget;
    // Tracking laws follow sinusoids, so q̇_d ≠ 0 enters their σ.
    const model::Morphology morph = model::preset("arachnid");
    VectorXd q0 = Eigen::Map<const VectorXd>(morph.posture.data(), n);
    ho.reference = std::make_shared<control::Sinusoids>(q0, VectorXd::Constant(n, 0.05),
                                                        VectorXd::LinSpaced(n, 0.5, 1.5),
                                                        VectorXd::LinSpaced(n, 0, 3));
    Fixture f("arachnid", ho);
    const auto& joints = f.model.joints();
    const int b0 = f.model.baseU();
    std::mt19937_64 rng(77);
    for (int trial = 0; trial < 6; ++trial) {
      const SimTK::State s = f.randomState(rng);
      const Dense d(f, s);
      const control::Measurement& m = f.host->measurement(s);  // only q_d, q̇_d, κ read
      const control::Gains& G = ho.law.gains;
      const double g = model::kGravity;
      VectorXd qd(n), e(n), qdd(n), Gj(n), hj(n), JcT(n);
      for (int k = 0; k < n; ++k) {
        qd[k] = d.u[int(joints[k].u)];
        e[k] = m.q_des[k] - s.getQ()[joints[k].q];
        qdd[k] = control::lawInfo(id).tracking ? m.qdot_des[k] : 0.0;
        Gj[k] = g * d.M(int(joints[k].u), b0 + 5);
        hj[k] = d.h[int(joints[k].u)];
        JcT[k] = d.JcT[int(joints[k].u)];
      }
      const Eigen::Matrix<double, 6, 1> ub = d.u.segment<6>(b0);
      double ubG = 0;
      for (int i = 0; i < 6; ++i) ubG += ub[i] * g * d.M(b0 + i, b0 + 5);
      const double ubh = ub.dot(d.h.segment<6>(b0));
      const Vector3d vc = d.J_com * d.u;
      const double mgz = d.mass * g * vc.z(), vcfg = vc.dot(-d.F_sum);
      const double a_f = ub.dot(G.K_F.cwiseProduct(ub)), a_j = e.dot(G.K_j.cwiseProduct(e)),
                   a_c = vc.dot(G.K_c.cwiseProduct(vc));
      const double track = qdd.dot(G.K_P.cwiseProduct(e));
      const double eps = ho.law.pss.eps;
      const VectorXd v = qd / std::max(qd.squaredNorm(), eps * eps);  // regularized
      VectorXd tau = G.K_P.cwiseProduct(e) - G.K_D.cwiseProduct(qd);
      double sigma = 0;
      using L = control::LawId;
      switch (id) {
        case L::pd: tau += Gj; break;
        case L::eq2: tau += Gj; sigma = ubG; break;
        case L::eq8: tau += Gj - hj; sigma = ubG - ubh; break;
        case L::eq10: tau += Gj - hj; sigma = ubG - ubh - a_f - a_j; break;
        case L::eq12: tau += Gj; sigma = ubG - track; break;
        case L::eq15: tau += Gj - hj; sigma = ubG - ubh - track - a_f - a_j; break;
        case L::eq22: sigma = mgz; break;
        case L::eq25: sigma = vcfg + mgz; break;
        case L::eq27: tau += JcT; sigma = vcfg + mgz - track - a_c; break;
        case L::eq36: {
          tau += JcT;  // κ = 1 at initialize: K_P = K_P,nom
          const double f_v = vcfg + mgz - track - a_c - a_j;
          const double S = budget / v.cwiseAbs().maxCoeff();
          sigma = std::clamp(f_v, -S, S);
          break;
        }
      }
      tau += v * sigma;
      const VectorXd& got = f.host->evaluation(s).tau;
      BOOST_TEST_INFO(control::toString(id) << " trial " << trial << " seed 77, " << d.contacts
                                            << " contacts");
      BOOST_TEST(relErr(got, tau) < 1e-10);
    }
  }
}

BOOST_AUTO_TEST_CASE(the_host_measures_only_what_the_law_reads) {
  // Each law's declared inputs (control::Inputs) are measured; the rest is NaN, so that a
  // law reading an undeclared field would show NaN in its torque.
  std::mt19937_64 rng(5);
  for (control::LawId id : control::allLaws()) {
    host::HostOptions ho;
    ho.law.id = id;
    ho.law.gains = control::Gains::defaults(14);
    if (id == control::LawId::eq36) ho.law.pss.budget = 1.5;
    Fixture f("arachnid", ho);
    const SimTK::State s = f.randomState(rng);
    const control::Measurement& m = f.host->measurement(s);
    const control::Inputs& in = control::lawInfo(id).inputs;
    BOOST_TEST_INFO(control::toString(id));
    BOOST_TEST(m.G_j.allFinite() == in.G);
    BOOST_TEST(m.h_j.allFinite() == in.h);
    BOOST_TEST(m.JcT_fg.allFinite() == in.JcT_fg);
    BOOST_TEST(f.host->evaluation(s).tau.allFinite());
  }
}

BOOST_AUTO_TEST_CASE(sampled_mode_holds_the_torque) {
  host::HostOptions ho;
  ho.law.id = control::LawId::eq22;
  ho.law.gains = control::Gains::defaults(14);
  ho.mode = host::Mode::sampled;
  ho.rate_hz = 100;
  Fixture f("arachnid", ho);
  std::mt19937_64 rng(5);
  SimTK::State s = f.randomState(rng);
  f.host->sample(s);
  f.model.system().realize(s, SimTK::Stage::Velocity);
  const VectorXd held = f.host->appliedTorque(s);
  BOOST_TEST(relErr(held, f.host->evaluation(s).tau) == 0);
  // Change the speeds: the law's torque changes, the applied (held) one does not.
  for (int i = 0; i < s.getNU(); ++i) s.updU()[i] += 0.1;
  f.model.system().realize(s, SimTK::Stage::Velocity);
  BOOST_TEST(relErr(f.host->evaluation(s).tau, held) > 1e-3);
  BOOST_TEST(relErr(f.host->appliedTorque(s), held) == 0);

  // In a run: rows inside one control period carry the same torque; the period's torque
  // equals the law evaluated at its first instant.
  sim::SimOptions so;
  so.duration = 0.1;
  so.output_interval = 0.0025;  // 4 rows per 10 ms period
  so.integrator = sim::IntegratorKind::rk_merson;
  sim::Simulation simulation(model::preset("arachnid"), ho, so);
  std::vector<sim::Sample> rows;
  simulation.run([&](const sim::Sample& r) { rows.push_back(r); });
  // A row at t belongs to the period [t_k, t_k+1) whose torque was sampled at t_k: a row
  // exactly at a sample instant is recorded after the sample there is taken.
  auto period = [](double t) { return static_cast<int>(std::floor(t * 100 + 1e-9)); };
  int compared = 0, changed = 0;
  for (size_t i = 1; i + 1 < rows.size(); ++i) {
    if (period(rows[i].t) == period(rows[i + 1].t)) {
      BOOST_TEST(rows[i].tau == rows[i + 1].tau);
      ++compared;
    } else if (rows[i].tau != rows[i + 1].tau) {
      ++changed;
    }
  }
  BOOST_TEST(compared >= 10);
  BOOST_TEST(changed >= 5);  // the torque does update at the samples
}

BOOST_AUTO_TEST_CASE(continuous_mode_refuses_dead_band_pss) {
  for (control::PssForm form : {control::PssForm::paper, control::PssForm::min_norm}) {
    host::HostOptions ho;
    ho.law.id = control::LawId::eq22;
    ho.law.gains = control::Gains::defaults(14);
    ho.law.pss.form = form;
    model::WalkerModel m(model::preset("arachnid"));
    try {
      host::ControllerHost h(m.legged(), ho);
      BOOST_FAIL("accepted a dead-band PSS in continuous mode");
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      BOOST_TEST(msg.find("dead band") != std::string::npos);
      BOOST_TEST(msg.find(control::toString(form)) != std::string::npos);
    }
  }
}

// The realistic tier's encoder-only GAF estimate on a standing walker: what the law sees
// at the samples against the exact contact forces.
BOOST_AUTO_TEST_CASE(encoder_gaf_estimate_matches_the_exact_gaf_standing) {
  host::HostOptions ho;
  ho.law.id = control::LawId::pd;
  ho.law.gains = control::Gains::defaults(14);
  ho.mode = host::Mode::sampled;
  ho.rate_hz = 1000;
  ho.sensing = true;
  ho.sensors.gaf = control::GafSource::encoder;
  sim::SimOptions so;
  so.duration = 0.5;
  so.integrator = sim::IntegratorKind::rk_merson;
  // Stand 0.5 s, then compare what the law saw at the last sample with the exact record.
  sim::Simulation again(model::preset("arachnid"), ho, so);
  SimTK::State last;  // the final State of the run
  {
    auto integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(again.model().system());
    SimTK::State s0 = again.initialState();
    again.host().initialize(s0);
    SimTK::TimeStepper ts(again.model().system(), *integ);
    ts.initialize(s0);
    ts.stepTo(0.5);
    last = integ->getState();
  }
  again.model().system().realize(last, SimTK::Stage::Acceleration);
  const control::Measurement& seen = again.host().sampledMeasurement(last);
  const control::Measurement& exact = again.host().measurement(last);
  const double mg = exact.mass * exact.g;
  BOOST_TEST(std::abs(seen.f_g.z() - exact.f_g.z()) < 0.05 * mg);
  BOOST_TEST(std::abs(seen.f_g.z() + mg) < 0.05 * mg);
  BOOST_TEST(seen.f_g.head<2>().norm() < 0.05 * mg);
  BOOST_TEST((seen.v_c - exact.v_c).norm() < 0.01);  // m/s, standing: both near zero
  // The law's joint view: 12-bit angles, filtered rates.
  for (int k = 0; k < 14; ++k)
    BOOST_TEST(std::abs(seen.q[k] - exact.q[k]) <= M_PI / 4096 + 0.01);
}

// The joints' mechanical stops (HostOptions::joint_stops): PD on the fixed base asked to
// hold a knee 0.3 rad past its upper limit stops just past the limit, where the stop's
// k x balances K_P e (x = K_P (0.3 - x) / k; by default k = 100 per rad times the 1.5 N m
// torque limit, or the model's own stiffness for the joint), and the physics balance closes
// with the stop's work W_stop.  Without stops the knee goes the whole way.
BOOST_AUTO_TEST_CASE(joint_stops_hold_a_joint_at_its_limit_and_book_their_work) {
  const model::Morphology preset = model::preset("arachnid");
  const int knee = 2;  // RR_knee
  const double upper = preset.joints()[knee]->upper;
  // q_d: the posture with the knee 0.3 rad past its limit, held (a zero-amplitude sinusoid).
  VectorXd q_d = Eigen::Map<const VectorXd>(preset.posture.data(), 14);
  q_d[knee] = upper + 0.3;
  const auto still = std::make_shared<control::Sinusoids>(q_d, VectorXd::Zero(14),
                                                          VectorXd::Ones(14), VectorXd::Zero(14));
  enum class Stops { defaults, the_models, none };
  for (const Stops stops : {Stops::defaults, Stops::the_models, Stops::none}) {
    model::Morphology m = preset;
    if (stops == Stops::the_models) {  // a soft stop from the model, 10x below the default
      m.walker().legs[0].joints[2].stop_stiffness = 15.0;
      m.walker().legs[0].joints[2].stop_dissipation = 0.5;
    }
    BOOST_TEST_CONTEXT("stops " << static_cast<int>(stops)) {
    host::HostOptions ho;
    ho.law.id = control::LawId::pd;
    ho.law.gains = control::Gains::defaults(14);
    ho.reference = still;
    ho.joint_stops = stops != Stops::none;
    sim::SimOptions so;
    so.duration = 2.0;
    so.accuracy = 1e-8;
    sim::Simulation simulation(m, ho, so, model::Mechanics::fixed_base);
    std::vector<sim::Sample> rows;
    const sim::RunResult r = simulation.run([&](const sim::Sample& x) { rows.push_back(x); });
    BOOST_TEST_REQUIRE(r.finished, r.stop_reason);
    const double q = rows.back().q[knee];
    const double k = stops == Stops::the_models ? 15.0 : 100 * m.joints()[knee]->torque_limit;
    const double kp = 2.0;
    if (stops != Stops::none) {
      BOOST_TEST(q - upper == kp * 0.3 / (k + kp), boost::test_tools::tolerance(1e-3));
      BOOST_TEST(rows.back().ledger.W_stop < -1e-6);  // the stop's damping took energy
    } else {
      BOOST_TEST(q - upper == 0.3, boost::test_tools::tolerance(1e-3));
      BOOST_TEST(rows.back().ledger.W_stop == 0);
    }
    double worst = 0;
    for (const sim::Sample& x : rows)
      worst = std::max(worst, std::abs(x.physicsEnergy() - rows.front().physicsEnergy()));
    BOOST_TEST(worst < 1e-6, "physics balance drift " << worst << " J");
    }
  }
}
