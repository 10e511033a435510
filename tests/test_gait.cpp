// Tests of the crawl gait (controller/gait.hpp): continuity, derivative, kinematics,
// timing and the impossible cases.  Forward kinematics is checked against an independent
// chain written here from the conventions of model/morphology.hpp, not only against the
// helper the gait uses.
#include <boost/test/unit_test.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <walker/controller/gait.hpp>
#include <walker/model/gait_geometry.hpp>
#include <walker/model/morphology.hpp>
#include <walker/tests/support/alloc_count.hpp>

using namespace walker;
using control::CrawlGait;
using control::GaitParams;
using model::gaitGeometry;

namespace {

struct Case {
  std::string label;
  model::Morphology m;
  GaitParams p;  // defaults, but duty 0.85 >= 1 - 1/6 for six legs
};

std::vector<Case> cases() {
  return {{"arachnid", model::preset("arachnid"), GaitParams{}},
          {"mammal", model::preset("mammal"), GaitParams{}},
          {"arachnid x6", model::withLegCount(model::preset("arachnid"), 6),
           GaitParams{0.04, 0.02, 2.0, 0.85}}};
}

Eigen::VectorXd posture(const model::Morphology& m) {
  Eigen::VectorXd q(m.jointCount());
  for (int i = 0; i < m.jointCount(); ++i) q[i] = m.posture[i];
  return q;
}

// Independent forward kinematics: homogeneous transforms along the chain.
Eigen::Vector3d fkIndependent(const model::Morphology& m, int leg, const Eigen::VectorXd& q) {
  using Eigen::Affine3d;
  auto v = [](const model::Vec3& a) { return Eigen::Vector3d(a[0], a[1], a[2]).normalized(); };
  auto p = [](const model::Vec3& a) { return Eigen::Vector3d(a[0], a[1], a[2]); };
  const int n = static_cast<int>(m.walker().legs.size());
  const model::Leg& L = m.walker().legs[leg];
  Affine3d X = Affine3d::Identity();  // segment in middle
  for (int k = 0; k < 2; ++k) {
    const auto& tj = m.walker().trunk_joints[k];
    if (tj.child != L.segment) continue;
    X = Eigen::Translation3d(p(tj.parent_point)) * Eigen::AngleAxisd(q[3 * n + k], v(tj.joint.axis)) *
        Eigen::Translation3d(-p(tj.child_point));
  }
  X = X * Eigen::Translation3d(p(L.mount_position)) *
      Eigen::AngleAxisd(L.mount_yaw, Eigen::Vector3d::UnitZ());
  for (int j = 0; j < 3; ++j)
    X = X * Eigen::AngleAxisd(q[3 * leg + j], v(L.joints[j].axis)) *
        Eigen::Translation3d(L.links[j].length, 0, 0);
  return X.translation();
}

struct Eval {
  Eigen::VectorXd q, qd;
};
Eval eval(const CrawlGait& g, double t) {
  Eval e{Eigen::VectorXd(g.jointCount()), Eigen::VectorXd(g.jointCount())};
  g.evaluate(t, e.q, e.qd);
  return e;
}

double tEnd(const CrawlGait& g) { return g.params().ramp + 2 * g.params().period; }

// Bounds on |q̇| and |q̈| (finite differences of q̇) over the ramp and two cycles.
void rateBounds(const CrawlGait& g, double& qd_max, double& qdd_max) {
  qd_max = 0;
  qdd_max = 0;
  const double dt = 1e-3;
  Eval prev = eval(g, 0);
  for (double t = dt; t <= tEnd(g); t += dt) {
    Eval e = eval(g, t);
    qd_max = std::max(qd_max, e.qd.cwiseAbs().maxCoeff());
    qdd_max = std::max(qdd_max, ((e.qd - prev.qd) / dt).cwiseAbs().maxCoeff());
    prev = std::move(e);
  }
}

template <class F>
std::string thrownMessage(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<nothing thrown>";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

BOOST_AUTO_TEST_CASE(starts_at_the_posture_and_holds_the_trunk) {
  for (const Case& c : cases()) {
    BOOST_TEST_CONTEXT(c.label) {
      const CrawlGait g(gaitGeometry(c.m), c.p);
      const Eigen::VectorXd q0 = posture(c.m);
      const Eval e = eval(g, 0);
      BOOST_TEST((e.q - q0).cwiseAbs().maxCoeff() == 0.0);
      BOOST_TEST(e.qd.cwiseAbs().maxCoeff() == 0.0);
      // IK of the neutral feet gives the posture back (the branch rule).
      for (int i = 0; i < g.legCount(); ++i) {
        const Eigen::Vector3d q = g.legIK(i, g.neutralFoot(i));
        BOOST_TEST((q - q0.segment<3>(3 * i)).cwiseAbs().maxCoeff() < 1e-12, g.legName(i));
        BOOST_TEST((control::footInBody(gaitGeometry(c.m), i, q0) - fkIndependent(c.m, i, q0)).norm() < 1e-14);
      }
      const int n = c.m.jointCount();
      for (double t = 0; t < tEnd(g); t += 0.01) {
        const Eval x = eval(g, t);
        BOOST_TEST(x.q[n - 2] == q0[n - 2]);
        BOOST_TEST(x.q[n - 1] == q0[n - 1]);
        BOOST_TEST(x.qd[n - 2] == 0.0);
        BOOST_TEST(x.qd[n - 1] == 0.0);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(four_leg_sequence_and_phases) {
  const CrawlGait g(gaitGeometry(model::preset("arachnid")));
  std::vector<std::string> names;
  for (int i : g.sequence()) names.push_back(g.legName(i));
  const std::vector<std::string> expected{"RL", "FL", "RR", "FR"};
  BOOST_TEST(names == expected, boost::test_tools::per_element());
  // RR, FR, FL, RL in file order; β = 0.8: RL 0, FL 0.2, RR 0.5, FR 0.7.
  BOOST_TEST(g.liftOffPhase(3) == 0.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(g.liftOffPhase(2) == 0.2, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(g.liftOffPhase(0) == 0.5, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(g.liftOffPhase(1) == 0.7, boost::test_tools::tolerance(1e-12));
  // Six legs: left rear to front then right rear to front.
  const CrawlGait g6(gaitGeometry(model::withLegCount(model::preset("arachnid"), 6)),
                     GaitParams{0.04, 0.02, 2.0, 0.85});
  names.clear();
  for (int i : g6.sequence()) names.push_back(g6.legName(i));
  const std::vector<std::string> expected6{"RL", "ML", "FL", "RR", "MR", "FR"};
  BOOST_TEST(names == expected6, boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(continuous_across_every_switch) {
  for (const Case& c : cases()) {
    BOOST_TEST_CONTEXT(c.label) {
      const CrawlGait g(gaitGeometry(c.m), c.p);
      double qd_max, qdd_max;
      rateBounds(g, qd_max, qdd_max);
      BOOST_TEST(qd_max > 0.0);
      const std::vector<double> sw = g.switchingTimes(0, tEnd(g));
      // Lift-off and touch-down of every leg twice in two cycles (the first leg's lift-off
      // at the end of the ramp and two cycles later on the interval's ends), and the
      // gait's switches during the ramp too (it is being faded in then).
      const double r = g.params().ramp, T = g.params().period;
      BOOST_TEST(std::is_sorted(sw.begin(), sw.end()));
      BOOST_TEST(std::count_if(sw.begin(), sw.end(), [&](double s) {
                   return s > r + 1e-9 && s < r + 2 * T - 1e-9;
                 }) == 4 * g.legCount() - 1);
      BOOST_TEST(std::count_if(sw.begin(), sw.end(), [&](double s) { return s < r; }) > 0);
      for (double ts : sw)
        for (double h : {1e-5, 1e-6, 1e-7}) {
          const Eval a = eval(g, ts - h), b = eval(g, ts + h);
          const double jump_q = (b.q - a.q).cwiseAbs().maxCoeff();
          const double jump_qd = (b.qd - a.qd).cwiseAbs().maxCoeff();
          BOOST_TEST_CONTEXT("t = " << ts << ", h = " << h) {
            BOOST_TEST(jump_q <= 2 * h * qd_max * 1.01 + 1e-13);
            BOOST_TEST(jump_qd <= 2 * h * qdd_max * 1.5 + 1e-10);
          }
        }
    }
  }
}

BOOST_AUTO_TEST_CASE(rate_is_the_derivative) {
  std::mt19937 rng(7);
  for (const Case& c : cases()) {
    BOOST_TEST_CONTEXT(c.label) {
      const CrawlGait g(gaitGeometry(c.m), c.p);
      std::uniform_real_distribution<double> U(0, tEnd(g));
      const double h = 1e-6;
      double worst = 0;
      for (int k = 0; k < 2000; ++k) {
        const double t = U(rng);
        const Eval e = eval(g, t), a = eval(g, t - h), b = eval(g, t + h);
        const Eigen::VectorXd fd = (b.q - a.q) / (2 * h);
        const double scale = std::max(e.qd.cwiseAbs().maxCoeff(), 1e-3);
        worst = std::max(worst, (fd - e.qd).cwiseAbs().maxCoeff() / scale);
      }
      BOOST_TEST(worst < 1e-5);
    }
  }
}

BOOST_AUTO_TEST_CASE(ik_reproduces_the_foot_targets) {
  for (const Case& c : cases()) {
    BOOST_TEST_CONTEXT(c.label) {
      const CrawlGait g(gaitGeometry(c.m), c.p);
      const double r = g.params().ramp;
      double worst_ik = 0, worst_eval = 0;
      for (double t = r; t < tEnd(g); t += 0.003) {
        const Eval e = eval(g, t);
        for (int i = 0; i < g.legCount(); ++i) {
          Eigen::Vector3d p, v;
          g.footTarget(i, t, p, v);
          Eigen::VectorXd q = posture(c.m);
          q.segment<3>(3 * i) = g.legIK(i, p);
          worst_ik = std::max(worst_ik, (fkIndependent(c.m, i, q) - p).norm());
          worst_eval = std::max(worst_eval, (fkIndependent(c.m, i, e.q) - p).norm());
        }
      }
      BOOST_TEST(worst_ik < 1e-9);
      BOOST_TEST(worst_eval < 1e-9);
    }
  }
}

BOOST_AUTO_TEST_CASE(one_swing_at_a_time) {
  for (const Case& c : cases()) {
    const int n = static_cast<int>(c.m.walker().legs.size());
    for (double duty : {0.9, 1.0 - 1.0 / n}) {
      BOOST_TEST_CONTEXT(c.label << ", duty " << duty) {
        GaitParams p;
        p.duty_factor = duty;
        const CrawlGait g(gaitGeometry(c.m), p);
        const std::vector<double> sw = g.switchingTimes(0, tEnd(g) + 1);
        int max_swinging = 0, min_swinging = n;
        double lift_in_swing = std::numeric_limits<double>::infinity();
        for (double t = p.ramp; t < tEnd(g); t += 1e-3) {
          const bool near_switch =
              std::any_of(sw.begin(), sw.end(), [&](double s) { return std::abs(s - t) < 1e-9; });
          if (near_switch) continue;
          int swinging = 0;
          for (int i = 0; i < n; ++i) {
            Eigen::Vector3d pos, vel;
            g.footTarget(i, t, pos, vel);
            const double lift = pos.z() - g.neutralFoot(i).z();
            if (g.inSwing(i, t)) {
              ++swinging;
              lift_in_swing = std::min(lift_in_swing, lift);
            } else {
              BOOST_TEST(std::abs(lift) < 1e-15);
            }
          }
          max_swinging = std::max(max_swinging, swinging);
          min_swinging = std::min(min_swinging, swinging);
        }
        BOOST_TEST(max_swinging == 1);
        if (duty == 1.0 - 1.0 / n) BOOST_TEST(min_swinging == 1);  // back to back
        else BOOST_TEST(min_swinging == 0);                        // all-feet support gaps
        BOOST_TEST(lift_in_swing > 0.0);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(stance_feet_move_backward_at_v) {
  for (const Case& c : cases()) {
    BOOST_TEST_CONTEXT(c.label) {
      const CrawlGait g(gaitGeometry(c.m), c.p);
      const GaitParams& p = g.params();
      const double v = p.step_length / (p.duty_factor * p.period);
      BOOST_TEST(g.stanceSpeed() == v, boost::test_tools::tolerance(1e-14));
      BOOST_TEST(g.bodySpeed() == v, boost::test_tools::tolerance(1e-14));
      const double dt = 1e-4;
      int checked = 0;
      for (double t = p.ramp + 0.005; t < tEnd(g); t += 0.01)
        for (int i = 0; i < g.legCount(); ++i) {
          if (g.inSwing(i, t - dt) || g.inSwing(i, t) || g.inSwing(i, t + dt)) continue;
          Eigen::Vector3d p0, v0, p1, v1;
          g.footTarget(i, t - dt, p0, v0);
          g.footTarget(i, t + dt, p1, v1);
          const Eigen::Vector3d rate = (p1 - p0) / (2 * dt);
          BOOST_TEST(rate.x() == -v, boost::test_tools::tolerance(1e-8));
          BOOST_TEST(std::abs(rate.y()) < 1e-12);
          BOOST_TEST(std::abs(rate.z()) < 1e-12);
          BOOST_TEST(v0.x() == -v, boost::test_tools::tolerance(1e-12));
          // Through the joint trajectory: FK of q_d moves the same way.
          const Eval a = eval(g, t - dt), b = eval(g, t + dt);
          const Eigen::Vector3d fk_rate =
              (fkIndependent(c.m, i, b.q) - fkIndependent(c.m, i, a.q)) / (2 * dt);
          BOOST_TEST((fk_rate - Eigen::Vector3d(-v, 0, 0)).norm() < 1e-8);
          // Stance stroke: within ±step_length/2 of neutral.
          BOOST_TEST(std::abs(p0.x() - g.neutralFoot(i).x()) <= p.step_length / 2 + 1e-12);
          ++checked;
        }
      BOOST_TEST(checked > 100);
    }
  }
}

BOOST_AUTO_TEST_CASE(stays_inside_the_joint_limits) {
  for (const Case& c : cases()) {
    BOOST_TEST_CONTEXT(c.label) {
      const CrawlGait g(gaitGeometry(c.m), c.p);
      const auto joints = c.m.joints();
      double margin = std::numeric_limits<double>::infinity();
      for (double t = 0; t < tEnd(g); t += 1e-3) {
        const Eval e = eval(g, t);
        for (int j = 0; j < c.m.jointCount(); ++j)
          margin = std::min({margin, e.q[j] - joints[j]->lower, joints[j]->upper - e.q[j]});
      }
      BOOST_TEST(margin > 0.0);
    }
  }
}

namespace {

// The smallest signed distance, over the ramp's end and two cycles, of the body origin
// from the edges of the convex hull of the stance feet (body frame, x-y): the static
// stability margin, with the origin standing in for the CoM (the presets are symmetric).
double staticMargin(const CrawlGait& g) {
  double margin = std::numeric_limits<double>::infinity();
  for (double t = g.params().ramp; t < tEnd(g); t += 1e-3) {
    std::vector<Eigen::Vector2d> pts;
    for (int i = 0; i < g.legCount(); ++i)
      if (!g.inSwing(i, t)) {
        Eigen::Vector3d p, v;
        g.footTarget(i, t, p, v);
        pts.emplace_back(p.x(), p.y());
      }
    // Convex hull (monotone chain), then the signed distance of the origin.
    std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
      return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
    auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
    };
    std::vector<Eigen::Vector2d> hull(2 * pts.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
      hull[k++] = pts[i];
    }
    for (std::size_t i = pts.size() - 1, lo = k + 1; i-- > 0;) {
      while (k >= lo && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
      hull[k++] = pts[i];
    }
    hull.resize(k - 1);
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()];
      d = std::min(d, cross(a, b, Eigen::Vector2d::Zero()) / (b - a).norm());
    }
    margin = std::min(margin, d);
  }
  return margin;
}

}  // namespace

BOOST_AUTO_TEST_CASE(body_origin_inside_the_support_polygon) {
  for (const Case& c : cases()) {
    BOOST_TEST_CONTEXT(c.label) {
      const double margin = staticMargin(CrawlGait(gaitGeometry(c.m), c.p));
      BOOST_TEST_MESSAGE(c.label << ": static stability margin of the body origin " << margin << " m");
      BOOST_TEST(margin > 0.0);
    }
  }
}

// The sway (GaitParams::sway): every foot gets the same body-frame y offset, +sway while
// the left legs swing and -sway while the right legs swing, so the trunk leans away from
// the swinging side and the static margin grows; q_d stays C1 and q̇_d its derivative;
// impossible uses are refused.
BOOST_AUTO_TEST_CASE(sway_leans_away_from_the_swinging_side) {
  for (const Case& c : cases()) {
    BOOST_TEST_CONTEXT(c.label) {
      GaitParams p = c.p;
      p.sway = 0.015;
      const CrawlGait g0(gaitGeometry(c.m), c.p), g(gaitGeometry(c.m), p);
      int left_checked = 0, right_checked = 0;
      for (double t = p.ramp; t < tEnd(g); t += 1e-3) {
        Eigen::Vector3d a, va, b, vb;
        double offset = 0;
        for (int i = 0; i < g.legCount(); ++i) {
          g0.footTarget(i, t, a, va);
          g.footTarget(i, t, b, vb);
          BOOST_TEST((b - a).x() == 0.0);
          BOOST_TEST((b - a).z() == 0.0);
          if (i == 0) offset = (b - a).y();
          BOOST_TEST((b - a).y() == offset, boost::test_tools::tolerance(1e-12));
        }
        bool left_swings = false, right_swings = false;
        for (int i = 0; i < g.legCount(); ++i)
          if (g.inSwing(i, t)) (g.neutralFoot(i).y() > 0 ? left_swings : right_swings) = true;
        if (left_swings) {
          BOOST_TEST(offset == p.sway, boost::test_tools::tolerance(1e-12));
          ++left_checked;
        }
        if (right_swings) {
          BOOST_TEST(offset == -p.sway, boost::test_tools::tolerance(1e-12));
          ++right_checked;
        }
      }
      BOOST_TEST(left_checked > 100);
      BOOST_TEST(right_checked > 100);
      const double m0 = staticMargin(g0), m1 = staticMargin(g);
      BOOST_TEST_MESSAGE(c.label << ": static margin " << m0 << " m without sway, " << m1 << " m with");
      BOOST_TEST(m1 > m0 + 0.005);
      // C1, and the rate is the derivative (as rate_is_the_derivative, at the sway's
      // transitions too).
      double qd_max, qdd_max;
      rateBounds(g, qd_max, qdd_max);
      BOOST_TEST(std::isfinite(qdd_max));
      // Central differences away from the instants where q̈_d jumps (C1, not C2 there):
      // the gait's switches and the ends of the sway's transitions.
      const double h = 1e-6, w = g.legCount() / 2 * (1 - p.duty_factor);
      std::vector<double> kinks = g.switchingTimes(0, tEnd(g));
      for (double k = 0; p.ramp + k * p.period <= tEnd(g); ++k)
        for (double f : {w, 0.5, 0.5 + w, 1.0}) kinks.push_back(p.ramp + (k + f) * p.period);
      double worst = 0;
      for (double t = 0.0005; t < tEnd(g); t += 0.0013) {
        if (std::any_of(kinks.begin(), kinks.end(), [&](double k) { return std::abs(t - k) < 2 * h; }))
          continue;
        const Eval e = eval(g, t), lo = eval(g, t - h), hi = eval(g, t + h);
        const double scale = std::max(e.qd.cwiseAbs().maxCoeff(), 1e-3);
        worst = std::max(worst, ((hi.q - lo.q) / (2 * h) - e.qd).cwiseAbs().maxCoeff() / scale);
      }
      BOOST_TEST(worst < 1e-5);
    }
  }
  // Refused: negative or non-finite, no all-feet-down phase (the regular crawl), no wave gait.
  const auto arachnid = gaitGeometry(model::preset("arachnid"));
  GaitParams p;
  p.sway = -0.01;
  BOOST_TEST(contains(thrownMessage([&] { CrawlGait(arachnid, p); }), "GaitParams.sway = -0.01"));
  p.sway = 0.01;
  p.duty_factor = 0.75;
  BOOST_TEST(contains(thrownMessage([&] { CrawlGait(arachnid, p); }), "no such phase"));
}

BOOST_AUTO_TEST_CASE(body_height_offsets_the_feet) {
  const model::Morphology m = model::preset("arachnid");
  const CrawlGait g0(gaitGeometry(m));
  GaitParams p;
  p.body_height = g0.postureHeight() + 0.01;
  const CrawlGait g(gaitGeometry(m), p);
  BOOST_TEST(g.bodyHeight() == p.body_height, boost::test_tools::tolerance(1e-12));
  for (int i = 0; i < g.legCount(); ++i) {
    Eigen::Vector3d a, va, b, vb;
    const double t = 1.234;
    g0.footTarget(i, t, a, va);
    g.footTarget(i, t, b, vb);
    BOOST_TEST((b - a - Eigen::Vector3d(0, 0, -0.01)).norm() < 1e-15);
  }
  // The posture height: the lowest foot sphere touches the ground.
  double z_min = 1e9;
  for (int i = 0; i < g0.legCount(); ++i) z_min = std::min(z_min, g0.neutralFoot(i).z());
  BOOST_TEST(g0.postureHeight() == m.walker().foot_radius - z_min, boost::test_tools::tolerance(1e-14));
}

// The shared counter (tests/support/alloc_count.hpp) sees operator new and malloc, and
// works under AddressSanitizer; the self-check shows that it counts here.
BOOST_AUTO_TEST_CASE(evaluate_does_not_allocate) {
  const CrawlGait g(gaitGeometry(model::preset("arachnid")));
  Eigen::VectorXd q(g.jointCount()), qd(g.jointCount());
  {
    walker::testing::alloc_count::Scope self_check;
    int* volatile p = new int(3);  // volatile: the pair may not be elided
    delete p;
    BOOST_TEST(self_check.allocations() > 0);
  }
  walker::testing::alloc_count::Scope scope;
  for (double t = 0; t < 5; t += 0.01) g.evaluate(t, q, qd);
  BOOST_TEST(scope.allocations() == 0);
}

BOOST_AUTO_TEST_CASE(bad_parameters_name_the_field_and_value) {
  const model::Morphology m = model::preset("arachnid");
  struct Bad {
    const char* field;
    const char* value;
    GaitParams p;
  };
  auto with = [](auto set) {
    GaitParams p;
    set(p);
    return p;
  };
  const std::vector<Bad> bad{
      {"duty_factor", "0.7", with([](GaitParams& p) { p.duty_factor = 0.7; })},
      {"duty_factor", "0.5", with([](GaitParams& p) { p.duty_factor = 0.5; })},
      {"duty_factor", "1", with([](GaitParams& p) { p.duty_factor = 1.0; })},
      {"period", "0", with([](GaitParams& p) { p.period = 0; })},
      {"period", "nan", with([](GaitParams& p) { p.period = std::nan(""); })},
      {"period", "1e-09", with([](GaitParams& p) { p.period = 1e-9; })},
      {"period", "0.099", with([](GaitParams& p) { p.period = 0.099; })},
      {"period", "20000", with([](GaitParams& p) { p.period = 2e4; })},
      {"step_length", "1.5", with([](GaitParams& p) { p.step_length = 1.5; })},
      {"step_height", "2", with([](GaitParams& p) { p.step_height = 2; })},
      {"step_length", "-0.01", with([](GaitParams& p) { p.step_length = -0.01; })},
      {"step_height", "-0.02", with([](GaitParams& p) { p.step_height = -0.02; })},
      {"ramp", "-1", with([](GaitParams& p) { p.ramp = -1; })},
      {"body_height", "-0.1", with([](GaitParams& p) { p.body_height = -0.1; })},
  };
  for (const Bad& b : bad) {
    const std::string msg = thrownMessage([&] { CrawlGait g(gaitGeometry(m), b.p); });
    BOOST_TEST_CONTEXT(msg) {
      BOOST_TEST(contains(msg, std::string("GaitParams.") + b.field + " = " + b.value));
    }
  }
  // duty_factor limits with 6 legs: 1 - 1/6.
  const model::Morphology m6 = model::withLegCount(m, 6);
  const std::string msg6 = thrownMessage([&] { CrawlGait g(gaitGeometry(m6), GaitParams{}); });
  BOOST_TEST(contains(msg6, "GaitParams.duty_factor = 0.8"), msg6);
  BOOST_TEST(contains(msg6, "1 - 1/6"), msg6);
  BOOST_CHECK_NO_THROW(CrawlGait(gaitGeometry(m), with([](GaitParams& p) { p.duty_factor = 0.75; })));
  BOOST_CHECK_NO_THROW(CrawlGait(gaitGeometry(m), with([](GaitParams& p) { p.ramp = 0; })));
  BOOST_CHECK_NO_THROW(CrawlGait(gaitGeometry(m), with([](GaitParams& p) { p.period = 0.1; })));
}

BOOST_AUTO_TEST_CASE(impossible_morphologies_and_footprints) {
  const model::Morphology m = model::preset("arachnid");
  {
    model::Morphology bad = m;
    bad.walker().legs[1].joints[2].axis = {0, 0, 1};
    const std::string msg = thrownMessage([&] { CrawlGait g(gaitGeometry(bad)); });
    BOOST_TEST(contains(msg, "leg FR"), msg);
    BOOST_TEST(contains(msg, "FR_knee"), msg);
  }
  {
    model::Morphology bad = m;
    bad.walker().legs[2].joints[0].axis = {1, 0, 0};
    const std::string msg = thrownMessage([&] { CrawlGait g(gaitGeometry(bad)); });
    BOOST_TEST(contains(msg, "FL_hip_yaw"), msg);
  }
  {
    const std::string msg = thrownMessage([&] { CrawlGait g(gaitGeometry(model::withLegCount(m, 2))); });
    BOOST_TEST(contains(msg, "at least 4 legs"), msg);
  }
  for (const char* name : {"arachnid", "mammal"}) {
    const model::Morphology mm = model::preset(name);
    GaitParams far;
    far.step_length = 0.4;  // ±0.2 m: beyond every leg's reach
    const std::string msg = thrownMessage([&] { CrawlGait g(gaitGeometry(mm), far); });
    BOOST_TEST(contains(msg, "leg RR"), msg);
    GaitParams high;
    high.body_height = 0.5;
    const std::string msg2 = thrownMessage([&] { CrawlGait g(gaitGeometry(mm), high); });
    BOOST_TEST(contains(msg2, "leg RR"), msg2);
    BOOST_TEST(contains(msg2, "workspace"), msg2);
  }
}
