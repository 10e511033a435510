// Tests of the control laws (controller/laws.hpp) against references written here from
// docs/theory.md sections 3-5, not against the code under test.
//
// Random inputs come from one seed (WALKER_TEST_SEED in the environment, else a fixed
// default); every failure message prints it.  At this level G, h, f_g, J_cᵀf_g, v_c, u_b
// are independent inputs: the identities that tie them together are the host's to test.
#include <boost/test/unit_test.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <walker/controller/laws.hpp>
#include <walker/controller/measurement.hpp>
#include <walker/controller/pss.hpp>
#include <walker/tests/support/alloc_count.hpp>

using namespace walker::control;

// =========================================================================================
// Allocation counting (tests/support/alloc_count.hpp): operator new and, on glibc, malloc
// & co. are counted, so that Eigen's storage is seen too.  The self-tests below check that
// both an Eigen temporary and an allocation inside walker_controller are counted, so a
// count of 0 means something.

namespace alloc_count {
/// Counts the allocations made while f runs.
template <class F>
long during(F&& f) {
  walker::testing::alloc_count::Scope scope;
  f();
  return scope.allocations();
}
}  // namespace alloc_count

// =========================================================================================
// Random inputs and the reference laws.

namespace {

std::uint64_t testSeed() {
  if (const char* s = std::getenv("WALKER_TEST_SEED")) return std::strtoull(s, nullptr, 10);
  return 20240611;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr PssForm kForms[] = {PssForm::paper, PssForm::min_norm, PssForm::regularized};
constexpr int kFeet = 4;

bool isRegulation(LawId id) {
  return id == LawId::pd || id == LawId::eq2 || id == LawId::eq8 || id == LawId::eq10 ||
         id == LawId::eq22 || id == LawId::eq25;
}
bool isModelFree(LawId id) {
  return id == LawId::eq22 || id == LawId::eq25 || id == LawId::eq27 || id == LawId::eq36;
}

struct Rng {
  explicit Rng(std::uint64_t seed) : gen(seed) {}
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(gen); }
  bool coin(double p) { return std::bernoulli_distribution(p)(gen); }
  void fill(Eigen::Ref<Eigen::VectorXd> x, double a, double b) {
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = uni(a, b);
  }
  std::mt19937_64 gen;
};

/// A random measurement: every quantity an independent random input.  A random subset of
/// the joint rates is small (below ε), so that the paper form's active set is partial.
Measurement randomMeasurement(Rng& r, int n, double qdot_scale = 1.0) {
  Measurement m(n, kFeet);
  m.t = r.uni(0, 10);
  r.fill(m.q, -1, 1);
  r.fill(m.q_des, -1, 1);
  r.fill(m.qdot, -2, 2);
  for (int i = 0; i < n; ++i)
    if (r.coin(0.3)) m.qdot[i] *= 1e-3;
  m.qdot *= qdot_scale;
  r.fill(m.qdot_des, -1, 1);
  m.mass = r.uni(0.5, 3);
  m.g = 9.81;
  r.fill(m.v_c, -0.5, 0.5);
  r.fill(m.u_b, -1, 1);
  r.fill(m.G_b, -5, 5);
  r.fill(m.G_j, -2, 2);
  r.fill(m.h_b, -5, 5);
  r.fill(m.h_j, -2, 2);
  r.fill(m.f_g, -3, 3);
  m.f_g.z() -= m.mass * m.g;
  r.fill(m.JcT_fg, -2, 2);
  for (int f = 0; f < kFeet; ++f) {
    for (int k = 0; k < 3; ++k) {
      m.foot_p_rel(k, f) = r.uni(-0.1, 0.1);
      m.foot_v_rel(k, f) = r.uni(-0.1, 0.1);
      m.foot_force(k, f) = r.uni(-3, 3);
    }
    m.foot_in_contact[f] = r.coin(0.5) ? 1 : 0;
  }
  return m;
}

LawParams randomParams(Rng& r, LawId id, int n, PssForm form, double budget) {
  LawParams p;
  p.id = id;
  p.gains = Gains::defaults(n);
  r.fill(p.gains.K_P, 0.5, 5);
  r.fill(p.gains.K_D, 0.01, 0.5);
  r.fill(p.gains.K_j, 0, 1e-2);
  r.fill(p.gains.K_F, 0, 1e-2);
  r.fill(p.gains.K_c, 0, 1e-2);
  p.pss.form = form;
  p.pss.eps = 1e-2;
  p.pss.budget = budget;
  p.law36.kappa_min = r.uni(0.05, 0.5);
  p.law36.kappa_rate_max = r.uni(1, 100);
  p.law36.kappa_rise_max = r.uni(0.1, 5);
  return p;
}

/// The reference result, computed with plain loops from the formulas.
struct Ref {
  std::vector<double> e, tau_rest, v, tau_pss, tau;
  double sigma = 0, sigma_applied = 0, f_v = 0, p_s = 0, kappa = 1, kappa_dot = 0, U_rate = 0;
  double a_f = 0, a_j = 0, a_c = 0, spring = 0, D = 0;
  bool active = false;
  double scale = 1;  ///< magnitude for relative comparisons
};

/// docs/theory.md section 3's three forms.
std::vector<double> refPss(const PssParams& p, const Eigen::VectorXd& qd, bool& active) {
  const int n = static_cast<int>(qd.size());
  std::vector<double> v(n, 0.0);
  double n2 = 0;
  for (int i = 0; i < n; ++i) n2 += qd[i] * qd[i];
  switch (p.form) {
    case PssForm::paper: {
      int r = 0;
      for (int i = 0; i < n; ++i) r += std::fabs(qd[i]) > p.eps;
      for (int i = 0; i < n; ++i)
        if (std::fabs(qd[i]) > p.eps) v[i] = 1.0 / (r * qd[i]);
      active = r > 0;
      break;
    }
    case PssForm::min_norm:
      active = std::sqrt(n2) > p.eps;
      if (active)
        for (int i = 0; i < n; ++i) v[i] = qd[i] / n2;
      break;
    case PssForm::regularized:
      active = std::sqrt(n2) >= p.eps;
      for (int i = 0; i < n; ++i) v[i] = qd[i] / std::max(n2, p.eps * p.eps);
      break;
  }
  return v;
}

/// docs/theory.md section 4's table: τ = K_P e - K_D q̇ + terms + v σ_applied.
Ref refLaw(const LawParams& p, const Measurement& m, double kappa_state) {
  const int n = m.jointCount();
  const Gains& g = p.gains;
  Ref r;
  r.e.resize(n);
  for (int i = 0; i < n; ++i) r.e[i] = m.q_des[i] - m.q[i];
  r.kappa = 1;
  if (p.id == LawId::eq36)
    r.kappa = std::min(1.0, std::max(p.law36.kappa_min, kappa_state));
  std::vector<double> KP(n);
  for (int i = 0; i < n; ++i) KP[i] = r.kappa * g.K_P[i];

  double ubG = 0, ubh = 0, af = 0, ac = 0, vcfg = 0, aj = 0, qdKe = 0, E = 0;
  for (int k = 0; k < 6; ++k) {
    ubG += m.u_b[k] * m.G_b[k];
    ubh += m.u_b[k] * m.h_b[k];
    af += g.K_F[k] * m.u_b[k] * m.u_b[k];
  }
  for (int k = 0; k < 3; ++k) {
    ac += g.K_c[k] * m.v_c[k] * m.v_c[k];
    vcfg += m.v_c[k] * m.f_g[k];
  }
  const double mgz = m.mass * m.g * m.v_c[2];
  for (int i = 0; i < n; ++i) {
    aj += g.K_j[i] * r.e[i] * r.e[i];
    qdKe += m.qdot_des[i] * KP[i] * r.e[i];
    E += g.K_P[i] * r.e[i] * r.e[i];
    r.spring += 0.5 * KP[i] * r.e[i] * r.e[i];
    r.D += g.K_D[i] * m.qdot[i] * m.qdot[i];
  }

  // terms: +G_j (tG), -h_j (th), +J_cᵀf_g (tJ); σ per law.
  bool tG = false, th = false, tJ = false, pss = true;
  double sigma = 0;
  switch (p.id) {
    case LawId::pd: tG = true; pss = false; break;
    case LawId::eq2: tG = true; sigma = ubG; break;
    case LawId::eq8: tG = th = true; sigma = ubG - ubh; break;
    case LawId::eq10:
      tG = th = true;
      r.a_f = af;
      r.a_j = aj;
      sigma = ubG - ubh - af - aj;
      break;
    case LawId::eq12: tG = true; sigma = ubG - qdKe; break;
    case LawId::eq15:
      tG = th = true;
      r.a_f = af;
      r.a_j = aj;
      sigma = ubG - ubh - qdKe - af - aj;
      break;
    case LawId::eq22: sigma = mgz; break;
    case LawId::eq25: sigma = vcfg + mgz; break;
    case LawId::eq27:
      tJ = true;
      r.a_c = ac;
      sigma = vcfg + mgz - qdKe - ac;
      break;
    case LawId::eq36:
      tJ = true;
      r.a_c = ac;
      r.a_j = aj;
      r.f_v = vcfg + mgz - qdKe - ac - aj;
      sigma = r.f_v;
      break;
  }
  r.tau_rest.resize(n);
  double mag = 1;
  for (int i = 0; i < n; ++i) {
    r.tau_rest[i] = KP[i] * r.e[i] - g.K_D[i] * m.qdot[i] + (tG ? m.G_j[i] : 0) -
                    (th ? m.h_j[i] : 0) + (tJ ? m.JcT_fg[i] : 0);
    mag = std::max(mag, std::fabs(KP[i] * r.e[i]) + std::fabs(g.K_D[i] * m.qdot[i]) +
                            std::fabs(m.G_j[i]) + std::fabs(m.h_j[i]) + std::fabs(m.JcT_fg[i]));
  }
  r.v.assign(n, 0.0);
  if (pss) r.v = refPss(p.pss, m.qdot, r.active);
  double vmax = 0;
  for (double x : r.v) vmax = std::max(vmax, std::fabs(x));
  const double S = (p.pss.budget > 0 && vmax > 0) ? p.pss.budget / vmax : kInf;
  r.sigma = pss ? sigma : 0;
  r.sigma_applied = std::min(S, std::max(-S, r.sigma));
  if (p.id == LawId::eq36) {
    r.p_s = r.f_v - r.sigma_applied;
    r.sigma = r.sigma_applied;
    // Law36Params: p_s < 0 -> κ̇ = max(2p_s/E, -rate_max), 0 at κ_min; p_s > 0 and κ < 1 ->
    // κ̇ = min(2p_s/E, rise_max); E = 0 -> 0.
    if (E > 0 && r.p_s < 0 && r.kappa > p.law36.kappa_min)
      r.kappa_dot = std::max(2 * r.p_s / E, -p.law36.kappa_rate_max);
    else if (E > 0 && r.p_s > 0 && r.kappa < 1)
      r.kappa_dot = std::min(2 * r.p_s / E, p.law36.kappa_rise_max);
    // A state outside [κ_min, 1] is read clamped: K_P frozen, nothing paid by κ̇.
    const bool inside = kappa_state >= p.law36.kappa_min && kappa_state <= 1;
    r.U_rate = 0.5 * (inside ? r.kappa_dot : 0.0) * E - r.p_s;
  }
  r.tau_pss.resize(n);
  r.tau.resize(n);
  double pmag = 0;
  for (int i = 0; i < n; ++i) {
    r.tau_pss[i] = r.v[i] * r.sigma_applied;
    r.tau[i] = r.tau_rest[i] + r.tau_pss[i];
    pmag = std::max(pmag, std::fabs(r.tau_pss[i]));
  }
  // σ's own terms set the scale of σ-related quantities.
  const double smag = std::fabs(ubG) + std::fabs(ubh) + std::fabs(qdKe) + std::fabs(vcfg) +
                      std::fabs(mgz) + af + aj + ac;
  r.scale = mag + pmag * (1 + smag / std::max(std::fabs(r.sigma_applied), 1e-300)) + smag;
  return r;
}

double maxErr(const Eigen::VectorXd& x, const std::vector<double>& ref) {
  double e = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) e = std::max(e, std::fabs(x[i] - ref[i]));
  return e;
}

#define CTX "seed " << seed << " trial " << k << " law " << toString(id) << " form " \
                    << toString(form) << " n " << n << " budget " << budget

/// All outputs of one evaluation, for bitwise comparisons.
std::vector<double> flatten(const Evaluation& ev) {
  std::vector<double> x;
  for (const Eigen::VectorXd* v : {&ev.e, &ev.tau, &ev.tau_rest, &ev.tau_pss, &ev.v})
    x.insert(x.end(), v->data(), v->data() + v->size());
  for (double s : {ev.sigma, ev.sigma_applied, ev.pss_power, ev.pss_active ? 1.0 : 0.0, ev.a_f,
                   ev.a_j, ev.a_c, ev.f_v, ev.p_s, ev.kappa, ev.kappa_dot, ev.U_rate,
                   ev.spring_energy, ev.D_rate})
    x.push_back(s);
  return x;
}
bool bitwiseEqual(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

// =========================================================================================

BOOST_AUTO_TEST_CASE(measurement_is_sized_and_zero) {
  const Measurement m(17, 5);
  BOOST_TEST(m.jointCount() == 17);
  BOOST_TEST(m.footCount() == 5);
  for (const Eigen::VectorXd* v :
       {&m.q, &m.qdot, &m.q_des, &m.qdot_des, &m.G_j, &m.h_j, &m.JcT_fg}) {
    BOOST_TEST(v->size() == 17);
    BOOST_TEST(v->isZero(0.0));
  }
  for (const Eigen::Matrix3Xd* f : {&m.foot_p_rel, &m.foot_v_rel, &m.foot_force}) {
    BOOST_TEST(f->rows() == 3);
    BOOST_TEST(f->cols() == 5);
    BOOST_TEST(f->isZero(0.0));
  }
  BOOST_TEST(m.foot_in_contact.size() == 5);
  BOOST_TEST(m.foot_in_contact.isZero(0.0));
  BOOST_TEST(m.mass == 0);
  BOOST_TEST(m.u_b.isZero(0.0));
}

BOOST_AUTO_TEST_CASE(torques_match_reference) {
  const std::uint64_t seed = testSeed();
  Rng rng(seed);
  for (int n : {14, 20}) {
    for (int k = 0; k < 150; ++k) {
      for (LawId id : allLaws()) {
        for (PssForm form : kForms) {
          for (int b = 0; b < 2; ++b) {
            // budget: off or binding-sized for the general laws; eq36 always has one.
            double budget = b == 0 ? 0.0 : rng.uni(0.2, 5);
            if (id == LawId::eq36 && budget == 0) budget = rng.coin(0.5) ? 1e9 : rng.uni(0.2, 5);
            const double qs = rng.coin(0.1) ? 3e-3 : 1.0;  // sometimes all rates near ε
            const Measurement m = randomMeasurement(rng, n, qs);
            const LawParams p = randomParams(rng, id, n, form, budget);
            LawState s;
            s.kappa = rng.coin(0.2) ? rng.uni(-0.5, 1.5) : rng.uni(p.law36.kappa_min, 1);
            if (rng.coin(0.1)) s.kappa = p.law36.kappa_min;
            if (rng.coin(0.1)) s.kappa = 1;
            Evaluation ev(n);
            evaluate(p, m, s, ev);
            const Ref r = refLaw(p, m, s.kappa);
            const double tol = 1e-12 * r.scale;
            BOOST_TEST(maxErr(ev.e, r.e) == 0.0, CTX);
            BOOST_TEST(maxErr(ev.tau_rest, r.tau_rest) <= tol, CTX << ": tau_rest");
            BOOST_TEST(maxErr(ev.v, r.v) <= 1e-13 * (1 + ev.v.lpNorm<Eigen::Infinity>()),
                       CTX << ": v");
            BOOST_TEST(maxErr(ev.tau_pss, r.tau_pss) <= tol, CTX << ": tau_pss");
            BOOST_TEST(maxErr(ev.tau, r.tau) <= tol, CTX << ": tau, err " << maxErr(ev.tau, r.tau));
            BOOST_TEST(ev.pss_active == r.active, CTX << ": pss_active");
            BOOST_TEST(std::fabs(ev.sigma - r.sigma) <= tol,
                       CTX << ": sigma " << ev.sigma << " vs " << r.sigma);
            BOOST_TEST(std::fabs(ev.sigma_applied - r.sigma_applied) <= tol,
                       CTX << ": sigma_applied");
            double pp = 0;
            for (int i = 0; i < n; ++i) pp += m.qdot[i] * r.tau_pss[i];
            BOOST_TEST(std::fabs(ev.pss_power - pp) <= tol * (1 + m.qdot.lpNorm<1>()),
                       CTX << ": pss_power");
            BOOST_TEST(std::fabs(ev.a_f - r.a_f) <= 1e-14, CTX << ": a_f");
            BOOST_TEST(std::fabs(ev.a_j - r.a_j) <= 1e-14, CTX << ": a_j");
            BOOST_TEST(std::fabs(ev.a_c - r.a_c) <= 1e-14, CTX << ": a_c");
            BOOST_TEST(std::fabs(ev.f_v - r.f_v) <= tol, CTX << ": f_v");
            BOOST_TEST(std::fabs(ev.p_s - r.p_s) <= tol, CTX << ": p_s");
            BOOST_TEST(ev.kappa == r.kappa, CTX << ": kappa");
            BOOST_TEST(
                std::fabs(ev.kappa_dot - r.kappa_dot) <= 1e-12 * (1 + std::fabs(r.kappa_dot)),
                CTX << ": kappa_dot " << ev.kappa_dot << " vs " << r.kappa_dot);
            BOOST_TEST(std::fabs(ev.U_rate - r.U_rate) <= tol,
                       CTX << ": U_rate " << ev.U_rate << " vs " << r.U_rate);
            BOOST_TEST(std::fabs(ev.spring_energy - r.spring) <= 1e-12 * (1 + r.spring),
                       CTX << ": spring");
            BOOST_TEST(std::fabs(ev.D_rate - r.D) <= 1e-12 * (1 + r.D), CTX << ": D_rate");
          }
        }
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(power_identity) {
  // q̇ᵀτ = q̇ᵀτ_rest + σ whenever the PSS is active and no budget binds (law 36: always,
  // since its σ is the clamped f_v - p_s).  When a budget binds, q̇ᵀτ = q̇ᵀτ_rest + σ_applied.
  const std::uint64_t seed = testSeed() + 1;
  Rng rng(seed);
  int checked = 0, binding = 0;
  for (int n : {14, 20}) {
    for (int k = 0; k < 300; ++k) {
      for (LawId id : paperLaws()) {
        for (PssForm form : kForms) {
          const double budget = id == LawId::eq36 ? (rng.coin(0.5) ? 1e9 : rng.uni(0.2, 5))
                                                  : (rng.coin(0.7) ? 0.0 : rng.uni(0.2, 5));
          const Measurement m = randomMeasurement(rng, n);
          const LawParams p = randomParams(rng, id, n, form, budget);
          LawState s;
          s.kappa = rng.uni(p.law36.kappa_min, 1);
          Evaluation ev(n);
          evaluate(p, m, s, ev);
          if (!ev.pss_active) continue;
          const double qt = m.qdot.dot(ev.tau), qr = m.qdot.dot(ev.tau_rest);
          const double scale = m.qdot.cwiseProduct(ev.tau).cwiseAbs().sum() +
                               m.qdot.cwiseProduct(ev.tau_rest).cwiseAbs().sum() +
                               std::fabs(ev.sigma) + 1;
          BOOST_TEST(std::fabs(qt - (qr + ev.sigma_applied)) <= 1e-13 * scale, CTX);
          BOOST_TEST(std::fabs(ev.pss_power - ev.sigma_applied) <= 1e-13 * scale, CTX);
          if (ev.sigma_applied == ev.sigma) {
            ++checked;
            BOOST_TEST(std::fabs(qt - (qr + ev.sigma)) <= 1e-13 * scale,
                       CTX << ": q'tau = " << qt << ", q'tau_rest + sigma = " << qr + ev.sigma);
          } else {
            ++binding;
            BOOST_TEST((id != LawId::eq36), CTX);
            BOOST_TEST(std::fabs(ev.sigma_applied) < std::fabs(ev.sigma), CTX);
          }
        }
      }
    }
  }
  BOOST_TEST(checked > 5000, "seed " << seed << ": only " << checked << " checks");
  BOOST_TEST(binding > 100, "seed " << seed);
}

BOOST_AUTO_TEST_CASE(regulation_laws_ignore_qdot_des) {
  const std::uint64_t seed = testSeed() + 2;
  Rng rng(seed);
  for (int k = 0; k < 200; ++k) {
    const int n = k % 2 ? 14 : 20;
    for (LawId id : allLaws()) {
      for (PssForm form : kForms) {
        const double budget = id == LawId::eq36 ? 1e9 : 0.0;
        Measurement m = randomMeasurement(rng, n);
        const LawParams p = randomParams(rng, id, n, form, budget);
        Evaluation a(n), b(n);
        evaluate(p, m, LawState{}, a);
        for (int i = 0; i < n; ++i) m.qdot_des[i] += rng.uni(0.5, 1.0);
        evaluate(p, m, LawState{}, b);
        if (isRegulation(id))
          BOOST_TEST(bitwiseEqual(flatten(a), flatten(b)), CTX << ": regulation law read qdot_d");
        else if (a.pss_active)
          BOOST_TEST(!bitwiseEqual(flatten(a), flatten(b)), CTX << ": tracking law ignored qdot_d");
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(model_free_laws_read_no_model_quantity) {
  const std::uint64_t seed = testSeed() + 3;
  Rng rng(seed);
  for (int k = 0; k < 100; ++k) {
    const int n = k % 2 ? 14 : 20;
    for (LawId id : allLaws()) {
      for (PssForm form : kForms) {
        const double budget = id == LawId::eq36 ? rng.uni(0.2, 5) : 0.0;
        Measurement m = randomMeasurement(rng, n);
        m.G_b.setConstant(kNaN);
        m.G_j.setConstant(kNaN);
        m.h_b.setConstant(kNaN);
        m.h_j.setConstant(kNaN);
        m.foot_p_rel.setConstant(kNaN);  // estimator inputs, not law inputs
        m.foot_v_rel.setConstant(kNaN);
        m.foot_force.setConstant(kNaN);
        const LawParams p = randomParams(rng, id, n, form, budget);
        Evaluation ev(n);
        evaluate(p, m, LawState{}, ev);
        const bool finite = ev.tau.allFinite() && ev.tau_rest.allFinite() &&
                            ev.tau_pss.allFinite() && std::isfinite(ev.sigma) &&
                            std::isfinite(ev.U_rate) && std::isfinite(ev.pss_power);
        BOOST_TEST(lawInfo(id).model_free == isModelFree(id), CTX);
        if (isModelFree(id))
          BOOST_TEST(finite, CTX << ": a model-free law read G or h");
        else
          BOOST_TEST(!ev.tau_rest.allFinite(), CTX << ": model-based law did not read G_j/h_j");
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(law36_feasibility) {
  const std::uint64_t seed = testSeed() + 4;
  Rng rng(seed);
  int n_neg = 0, n_pos = 0, n_min = 0, n_rate = 0;
  for (int k = 0; k < 4000; ++k) {
    const int n = k % 2 ? 14 : 20;
    const LawId id = LawId::eq36;
    const PssForm form = kForms[k % 3];
    const double budget = rng.uni(0.05, 2);
    Measurement m = randomMeasurement(rng, n);
    // Large |f_v| so the clamp binds often, either sign.
    m.v_c *= rng.uni(1, 20);
    LawParams p = randomParams(rng, id, n, form, budget);
    p.law36.kappa_rate_max = rng.coin(0.8) ? 1e12 : rng.uni(0.01, 1);
    LawState s;
    s.kappa = rng.uni(p.law36.kappa_min, 1);
    if (rng.coin(0.15)) s.kappa = p.law36.kappa_min;
    if (rng.coin(0.15)) s.kappa = 1;
    Evaluation ev(n);
    evaluate(p, m, s, ev);

    double vmax = ev.v.cwiseAbs().maxCoeff(), E = 0;
    for (int i = 0; i < n; ++i) E += p.gains.K_P[i] * ev.e[i] * ev.e[i];
    const double S = vmax > 0 ? budget / vmax : kInf;
    BOOST_TEST(std::fabs(ev.sigma) <= S, CTX << ": |sigma| = " << ev.sigma << " > S = " << S);
    BOOST_TEST(ev.sigma == ev.sigma_applied, CTX);
    BOOST_TEST(ev.p_s == ev.f_v - ev.sigma, CTX << ": p_s != f_v - sigma");
    for (int i = 0; i < n; ++i)
      BOOST_TEST(std::fabs(ev.tau_pss[i]) <= budget, CTX << " joint " << i);
    if (std::fabs(ev.f_v) <= S) BOOST_TEST(ev.p_s == 0.0, CTX << ": p_s without a binding clamp");

    const bool at_min = ev.kappa <= p.law36.kappa_min;
    const double pay = 2 * ev.p_s / E;
    if (ev.p_s < 0 && !at_min) {
      ++n_neg;
      if (pay >= -p.law36.kappa_rate_max) {
        // κ̇ pays for the withheld dissipation exactly: U' = 0.
        BOOST_TEST(std::fabs(ev.U_rate) <= 1e-12 * std::fabs(ev.p_s),
                   CTX << ": U_rate = " << ev.U_rate);
        BOOST_TEST(std::fabs(ev.kappa_dot - pay) <= 1e-13 * std::fabs(pay), CTX);
      } else {
        ++n_rate;
        BOOST_TEST(ev.kappa_dot == -p.law36.kappa_rate_max, CTX);
        BOOST_TEST(ev.U_rate > 0, CTX << ": the rate bound binds, yet nothing unpaid");
      }
    }
    if (ev.p_s < 0 && at_min) {
      ++n_min;
      BOOST_TEST(ev.kappa_dot == 0.0, CTX);
      BOOST_TEST(ev.U_rate > 0, CTX << ": at kappa_min with p_s < 0, U_rate = " << ev.U_rate);
      BOOST_TEST(ev.U_rate == -ev.p_s, CTX);
    }
    if (ev.p_s > 0 && ev.kappa < 1) {
      ++n_pos;
      BOOST_TEST(ev.kappa_dot > 0, CTX << ": kappa_dot = " << ev.kappa_dot << " with surplus");
      BOOST_TEST(ev.kappa_dot <= p.law36.kappa_rise_max, CTX);
      BOOST_TEST(ev.U_rate <= 1e-12 * std::fabs(ev.p_s), CTX << ": surplus counted as unpaid");
    }
    if (ev.p_s > 0 && ev.kappa >= 1) BOOST_TEST(ev.kappa_dot == 0.0, CTX);
    if (ev.p_s == 0) {
      BOOST_TEST(ev.kappa_dot == 0.0, CTX);
      BOOST_TEST(ev.U_rate == 0.0, CTX);
    }
    // K_P = κ K_P,nom with the clamped κ.
    BOOST_TEST(std::fabs(ev.spring_energy - 0.5 * ev.kappa * E) <= 1e-13 * (1 + E), CTX);
  }
  BOOST_TEST(n_neg > 100, "seed " << seed);
  BOOST_TEST(n_pos > 100, "seed " << seed);
  BOOST_TEST(n_min > 20, "seed " << seed);
  BOOST_TEST(n_rate > 20, "seed " << seed);
}

BOOST_AUTO_TEST_CASE(law36_edge_cases) {
  const int n = 14;
  Measurement m(n, kFeet);
  m.mass = 1.2;
  m.qdot.setConstant(1.0);
  m.v_c = Eigen::Vector3d(0, 0, -1.0);  // falling: f_v ≈ -m g - a_c < 0
  LawParams p;
  p.id = LawId::eq36;
  p.gains = Gains::defaults(n);
  p.pss.budget = 0.01;
  LawState s;
  Evaluation ev(n);

  // e = 0: nothing can pay, κ̇ = 0, U' = -p_s.
  evaluate(p, m, s, ev);
  BOOST_TEST(ev.p_s < 0);
  BOOST_TEST(ev.kappa_dot == 0.0);
  BOOST_TEST(ev.U_rate == -ev.p_s);

  // κ read clamped into [kappa_min, 1].
  m.q_des.setConstant(0.1);
  s.kappa = 7;
  evaluate(p, m, s, ev);
  BOOST_TEST(ev.kappa == 1.0);
  s.kappa = -3;
  evaluate(p, m, s, ev);
  BOOST_TEST(ev.kappa == p.law36.kappa_min);
  BOOST_TEST(ev.kappa_dot == 0.0);
  BOOST_TEST(std::fabs(ev.tau_rest[0] - (p.law36.kappa_min * 2.0 * 0.1 - 0.05 * 1.0)) <= 1e-15);

  // A state above 1 (integrator overshoot) with p_s < 0: κ̇ < 0 steers it back, but K_P is
  // frozen at K_P,nom until it returns, so nothing is paid: U' = -p_s.
  s.kappa = 1.01;
  evaluate(p, m, s, ev);
  BOOST_TEST(ev.kappa == 1.0);
  BOOST_TEST(ev.p_s < 0);
  BOOST_TEST(ev.kappa_dot < 0);
  BOOST_TEST(ev.U_rate == -ev.p_s);
  s.kappa = 1.0;  // on the boundary K_P does move at κ̇ (rate bound lifted: pays exactly)
  p.law36.kappa_rate_max = 1e6;
  evaluate(p, m, s, ev);
  BOOST_TEST(ev.kappa_dot < 0);
  BOOST_TEST(std::fabs(ev.U_rate) <= 1e-12 * std::fabs(ev.p_s));
  p.law36.kappa_rate_max = Law36Params{}.kappa_rate_max;
  // Below κ_min with surplus dissipation: κ̇ > 0 steers it back, K_P frozen meanwhile.
  m.v_c = Eigen::Vector3d(0, 0, 1.0);  // rising: f_v ≈ m g > 0
  s.kappa = p.law36.kappa_min * 0.5;
  evaluate(p, m, s, ev);
  BOOST_TEST(ev.p_s > 0);
  BOOST_TEST(ev.kappa_dot > 0);
  BOOST_TEST(ev.U_rate == -ev.p_s);
  m.v_c = Eigen::Vector3d(0, 0, -1.0);

  // v = 0 (dead band, rates at rest): S = inf, σ = f_v, p_s = 0, nothing injected.
  p.pss.form = PssForm::paper;
  m.qdot.setZero();
  s.kappa = 0.5;
  evaluate(p, m, s, ev);
  BOOST_TEST(!ev.pss_active);
  BOOST_TEST(ev.sigma == ev.f_v);
  BOOST_TEST(ev.p_s == 0.0);
  BOOST_TEST(ev.kappa_dot == 0.0);
  BOOST_TEST(ev.tau_pss.isZero(0.0));
}

BOOST_AUTO_TEST_CASE(evaluation_allocates_nothing) {
  // Self-tests: the counters see operator new, an Eigen temporary, and an allocation made
  // inside walker_controller.
  volatile double sink = 0;
  BOOST_TEST(alloc_count::during([&] {
               int* volatile p = new int(3);  // volatile: the pair may not be elided
               delete p;
             }) > 0);
#if defined(__GLIBC__)
  const Eigen::VectorXd a = Eigen::VectorXd::Ones(20), b = Eigen::VectorXd::Ones(20);
  BOOST_TEST(alloc_count::during([&] {
               Eigen::VectorXd c = a + b;  // allocates
               sink = sink + c.sum();
             }) > 0);
  BOOST_TEST(alloc_count::during([&] {
               const Gains g = Gains::defaults(20);
               sink = sink + g.K_P.sum();
             }) > 0);
#endif

  const std::uint64_t seed = testSeed() + 5;
  Rng rng(seed);
  for (int n : {1, 14, 20, 57}) {
    for (LawId id : allLaws()) {
      for (PssForm form : kForms) {
        for (double budget : {0.0, 0.3}) {
          const double b = id == LawId::eq36 && budget == 0 ? 1.0 : budget;
          const Measurement m = randomMeasurement(rng, n);
          const Measurement m2 = randomMeasurement(rng, n, 1e-3);
          const LawParams p = randomParams(rng, id, n, form, b);
          LawState s;
          s.kappa = 0.5;
          Evaluation ev(n);
          evaluate(p, m, s, ev);  // warm-up
          const long count = alloc_count::during([&] {
            for (int rep = 0; rep < 3; ++rep) {
              evaluate(p, m, s, ev);
              evaluate(p, m2, s, ev);
            }
            sink = sink + ev.tau.sum();
          });
          BOOST_TEST(count == 0, "seed " << seed << " law " << toString(id)
                                         << " form " << toString(form) << " n " << n
                                         << " budget " << b << ": " << count << " allocations");
        }
      }
    }
  }
  (void)sink;
}

BOOST_AUTO_TEST_CASE(repeated_evaluation_is_bit_identical) {
  const std::uint64_t seed = testSeed() + 6;
  Rng rng(seed);
  for (int k = 0; k < 50; ++k) {
    const int n = k % 2 ? 14 : 20;
    for (LawId id : allLaws()) {
      for (PssForm form : kForms) {
        const double budget = rng.coin(0.5) ? rng.uni(0.2, 3) : (id == LawId::eq36 ? 1e9 : 0.0);
        const Measurement m = randomMeasurement(rng, n), other = randomMeasurement(rng, n);
        const LawParams p = randomParams(rng, id, n, form, budget);
        LawParams q = randomParams(rng, LawId::eq36, n, form, 0.5);
        LawState s;
        s.kappa = rng.uni(0.1, 1);
        Evaluation ev(n);
        evaluate(p, m, s, ev);
        const std::vector<double> first = flatten(ev);
        evaluate(q, other, s, ev);  // dirty every field
        evaluate(p, m, s, ev);
        BOOST_TEST(bitwiseEqual(first, flatten(ev)), CTX);
        Evaluation fresh(n);
        evaluate(p, m, s, fresh);
        BOOST_TEST(bitwiseEqual(first, flatten(fresh)), CTX);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(pd_law_has_no_pss) {
  const std::uint64_t seed = testSeed() + 7;
  Rng rng(seed);
  const int n = 14;
  const Measurement m = randomMeasurement(rng, n);
  const LawParams p = randomParams(rng, LawId::pd, n, PssForm::regularized, 0.0);
  Evaluation ev(n);
  evaluate(p, m, LawState{}, ev);
  BOOST_TEST(ev.tau_pss.isZero(0.0));
  BOOST_TEST(ev.v.isZero(0.0));
  BOOST_TEST(!ev.pss_active);
  BOOST_TEST(ev.sigma == 0.0);
  for (int i = 0; i < n; ++i)
    BOOST_TEST(
        ev.tau[i] == p.gains.K_P[i] * (m.q_des[i] - m.q[i]) - p.gains.K_D[i] * m.qdot[i] + m.G_j[i],
        "seed " << seed << " joint " << i);
  BOOST_TEST((lawInfo(LawId::pd).claim.kind == Claim::Kind::none));
  BOOST_TEST(!lawInfo(LawId::pd).has_pss);
}

// Deliberately a copy of docs/theory.md section 5, written here and not read from
// verification/oracle/paper_claims.cpp or the law files: this pure test of the declarations needs
// a reference of the paper that is neither the code under test (controller/laws/) nor the
// checker's own table (which the `claims` check compares with the declarations at run time),
// so that a slip in either is caught by one of the two comparisons.
BOOST_AUTO_TEST_CASE(claims_match_spec_section5) {
  using K = Claim::Kind;
  struct Row {
    LawId id;
    int eq;
    K kind;
    int paper_eq;
    Supply closure;
    bool A_f, A_j, A_c, W_rot, U;
    Supply literal;
    bool literal_minus_W_rot;
    bool model_free, tracking;
  };
  const Row rows[] = {
      {LawId::pd, 0, K::none, 0, Supply::none, 0, 0, 0, 0, 0, Supply::none, 0, false, false},
      {LawId::eq2, 2, K::passivity, 7, Supply::W_c, 0, 0, 0, 0, 0, Supply::W_c, 0, false, false},
      {LawId::eq8, 8, K::lyapunov, 9, Supply::none, 0, 0, 0, 0, 0, Supply::none, 0, false, false},
      {LawId::eq10, 10, K::lyapunov, 11, Supply::none, 1, 1, 0, 0, 0, Supply::none, 0, false,
       false},
      {LawId::eq12, 12, K::passivity, 7, Supply::W_c, 0, 0, 0, 0, 0, Supply::W_c, 0, false, true},
      {LawId::eq15, 15, K::lyapunov, 11, Supply::none, 1, 1, 0, 0, 0, Supply::none, 0, false, true},
      {LawId::eq22, 22, K::passivity, 24, Supply::W_c, 0, 0, 0, 0, 0, Supply::W_c, 1, true, false},
      {LawId::eq25, 25, K::passivity, 26, Supply::W_rel, 0, 0, 0, 0, 0, Supply::W_rel, 1, true,
       false},
      {LawId::eq27, 27, K::lyapunov, 30, Supply::none, 0, 0, 1, 1, 0, Supply::none, 0, true, true},
      {LawId::eq36, 36, K::lyapunov, 37, Supply::none, 0, 1, 1, 1, 1, Supply::none, 0, true, true},
  };
  for (const Row& r : rows) {
    const LawInfo& info = lawInfo(r.id);
    const Claim& c = info.claim;
    const std::string ctx = toString(r.id);
    BOOST_TEST((info.id == r.id), ctx);
    BOOST_TEST(info.equation == r.eq, ctx);
    BOOST_TEST((c.kind == r.kind), ctx);
    BOOST_TEST(c.paper_equation == r.paper_eq, ctx);
    BOOST_TEST((c.closure_supply == r.closure), ctx);
    BOOST_TEST(c.A_f == r.A_f, ctx);
    BOOST_TEST(c.A_j == r.A_j, ctx);
    BOOST_TEST(c.A_c == r.A_c, ctx);
    BOOST_TEST(c.W_rot == r.W_rot, ctx);
    BOOST_TEST(c.U == r.U, ctx);
    BOOST_TEST((c.literal_supply == r.literal), ctx);
    BOOST_TEST(c.literal_minus_W_rot == r.literal_minus_W_rot, ctx);
    BOOST_TEST(info.model_free == r.model_free, ctx);
    BOOST_TEST(info.tracking == r.tracking, ctx);
    BOOST_TEST(info.has_pss == (r.id != LawId::pd), ctx);
    BOOST_TEST(std::string(c.storage).size() > 0, ctx);
    BOOST_TEST(std::string(c.literal).size() > 0, ctx);
    BOOST_TEST(std::string(c.accounted).size() > 0, ctx);
  }
}

BOOST_AUTO_TEST_CASE(ids_and_names) {
  BOOST_TEST(allLaws().size() == 10u);
  BOOST_TEST((allLaws()[0] == LawId::pd));
  for (std::size_t i = 0; i < paperLaws().size(); ++i)
    BOOST_TEST((paperLaws()[i] == allLaws()[i + 1]));
  for (LawId id : allLaws()) BOOST_TEST((parseLawId(toString(id)) == id));
  BOOST_TEST(std::string(toString(LawId::eq36)) == "eq36");
  BOOST_TEST(std::string(toString(Supply::W_rel)) == "W_rel");
  try {
    parseLawId("eq99");
    BOOST_ERROR("parseLawId accepted eq99");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    BOOST_TEST(what.find("eq99") != std::string::npos, what);
    for (LawId id : allLaws()) BOOST_TEST(what.find(toString(id)) != std::string::npos, what);
  }
}

BOOST_AUTO_TEST_CASE(defaults_and_validate) {
  const int n = 14;
  const Gains g = Gains::defaults(n);
  BOOST_TEST(g.K_P.size() == n);
  BOOST_TEST((g.K_P.array() == 2.0).all());
  BOOST_TEST((g.K_D.array() == 0.05).all());
  BOOST_TEST((g.K_j.array() == 1e-3).all());
  BOOST_TEST((g.K_F.array() == 1e-3).all());
  BOOST_TEST((g.K_c.array() == 1e-3).all());

  LawParams ok;
  ok.gains = g;
  for (LawId id : allLaws()) {
    ok.id = id;
    ok.pss.budget = id == LawId::eq36 ? 1.5 : 0.0;
    BOOST_CHECK_NO_THROW(validate(ok, n));
  }

  // Each mutation must be rejected with a message naming the field (and the value).
  struct Bad {
    const char* expect;  ///< substring of the message
    void (*mutate)(LawParams&);
  };
  const Bad bad[] = {
      {"gains.K_P[3] = -1: expected > 0", [](LawParams& p) { p.gains.K_P[3] = -1; }},
      {"gains.K_P[0] = 0", [](LawParams& p) { p.gains.K_P[0] = 0; }},
      {"gains.K_P[5] = nan", [](LawParams& p) { p.gains.K_P[5] = kNaN; }},
      {"gains.K_D[2] = -0.5", [](LawParams& p) { p.gains.K_D[2] = -0.5; }},
      {"gains.K_D[13] = 0", [](LawParams& p) { p.gains.K_D[13] = 0; }},
      {"gains.K_j[1] = -0.001", [](LawParams& p) { p.gains.K_j[1] = -1e-3; }},
      {"gains.K_F[4] = -1", [](LawParams& p) { p.gains.K_F[4] = -1; }},
      {"gains.K_c[2] = -2", [](LawParams& p) { p.gains.K_c[2] = -2; }},
      {"gains.K_P has size 13",
       [](LawParams& p) { p.gains.K_P.resize(13); p.gains.K_P.setOnes(); }},
      {"gains.K_D has size 15",
       [](LawParams& p) { p.gains.K_D.resize(15); p.gains.K_D.setOnes(); }},
      {"gains.K_j has size 0", [](LawParams& p) { p.gains.K_j.resize(0); }},
      {"pss.eps = 0", [](LawParams& p) { p.pss.eps = 0; }},
      {"pss.eps = -0.01", [](LawParams& p) { p.pss.eps = -0.01; }},
      {"pss.budget = -1", [](LawParams& p) { p.pss.budget = -1; }},
      {"pss.budget = 0", [](LawParams& p) { p.id = LawId::eq36; p.pss.budget = 0; }},
      {"law36.kappa_min = 0", [](LawParams& p) { p.law36.kappa_min = 0; }},
      {"law36.kappa_min = 1.5", [](LawParams& p) { p.law36.kappa_min = 1.5; }},
      {"law36.kappa_rate_max = 0", [](LawParams& p) { p.law36.kappa_rate_max = 0; }},
      {"law36.kappa_rise_max = -1", [](LawParams& p) { p.law36.kappa_rise_max = -1; }},
  };
  for (const Bad& b : bad) {
    LawParams p;
    p.id = LawId::eq22;
    p.gains = g;
    b.mutate(p);
    try {
      validate(p, n);
      BOOST_ERROR("validate accepted a bad parameter: " << b.expect);
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      BOOST_TEST(what.find(b.expect) != std::string::npos,
                 "message '" << what << "' lacks '" << b.expect << "'");
    }
  }
  // kappa_min = 1 is allowed (no stiffness modulation).
  LawParams p;
  p.id = LawId::eq36;
  p.gains = g;
  p.pss.budget = 1;
  p.law36.kappa_min = 1;
  BOOST_CHECK_NO_THROW(validate(p, n));
  // n_joints must agree with the gains and be positive.
  BOOST_CHECK_THROW(validate(p, 20), std::invalid_argument);
  BOOST_CHECK_THROW(validate(p, 0), std::invalid_argument);
}

// Law (36) on real actuators: the PSS budget includes each actuator's headroom, so the
// commanded torque stays within the limits wherever τ_rest itself does.
BOOST_AUTO_TEST_CASE(law36_torque_headroom_keeps_the_input_feasible) {
  const int n = 14;
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> u(-1, 1);
  LawParams p;
  p.id = LawId::eq36;
  p.gains = Gains::defaults(n);
  p.pss.budget = 10.0;  // loose: the headroom is what binds
  p.law36.torque_limits = Eigen::VectorXd::Constant(n, 1.5);
  validate(p, n);
  Measurement m(n, 4);
  Evaluation e(n);
  int bound = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    m.mass = 1.2;
    for (int k = 0; k < n; ++k) {
      m.q[k] = 0.3 * u(rng);
      m.qdot[k] = 0.5 * u(rng);
      m.q_des[k] = 0.3 * u(rng);
      m.qdot_des[k] = u(rng);
      m.JcT_fg[k] = 0.5 * u(rng);
    }
    m.v_c = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.2;
    m.f_g = Eigen::Vector3d(u(rng), u(rng), -11.8 + u(rng)) * 1.0;
    LawState s;
    evaluate(p, m, s, e);
    bool rest_ok = true;
    for (int k = 0; k < n; ++k) rest_ok = rest_ok && std::abs(e.tau_rest[k]) <= 1.5;
    if (!rest_ok) continue;
    for (int k = 0; k < n; ++k)
      BOOST_TEST(std::abs(e.tau[k]) <= 1.5 * (1 + 1e-12), "trial " << trial);
    bound += e.p_s != 0;
  }
  BOOST_TEST(bound > 10);  // the headroom did bind, so the test means something
  p.law36.torque_limits = Eigen::VectorXd::Constant(n - 1, 1.5);
  BOOST_CHECK_THROW(validate(p, n), std::invalid_argument);
}
