#include <walker/verification/oracle/held_damping.hpp>
#include <walker/verification/simulation/controller_file.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include <walker/core/constants.hpp>
#include <walker/core/json_reader.hpp>
#include <walker/model/morphology.hpp>
#include <walker/model/robot.hpp>

namespace walker::verify {
namespace {

using json::Json;
using json::ObjectReader;

// Bounds far beyond any gain that makes sense on a legged robot (the defaults are 2, 0.05
// and 1e-3), so that a typo (1e308) is refused before it reaches a torque.
constexpr json::Range kKP{0, 1e4, false, "N m/rad"};
constexpr json::Range kKD{0, 1e3, false, "N m s/rad"};
constexpr json::Range kKj{0, 1e3, true, "W/rad^2"};
constexpr json::Range kKF{0, 1e3, true, "on u_b = [w; v]"};
constexpr json::Range kKc{0, 1e3, true, "W s^2/m^2"};
constexpr json::Range kKappaRate{0, 1e6, false, "1/s"};

// A gain given as one number for every component, or as an array of `size` numbers.
template <typename Vec>
void readGain(ObjectReader& r, const std::string& key, Vec& out, int size, const json::Range& range) {
  if (!r.has(key)) return;
  const Json* v = r.get(key, "a number or an array");
  const std::string path = r.path(key);
  if (v->is_number()) {
    if (json::checkNumber(r.log(), path, v->get<double>(), range)) out.setConstant(size, v->get<double>());
  } else if (v->is_array() && static_cast<int>(v->size()) == size) {
    out.resize(size);
    for (int i = 0; i < size; ++i) {
      const std::string element = json::childPath(path, i);
      if (!(*v)[i].is_number())
        r.log().report(element, json::text((*v)[i]), "a number");
      else if (json::checkNumber(r.log(), element, (*v)[i].get<double>(), range))
        out[i] = (*v)[i].get<double>();
    }
  } else {
    r.log().report(path, json::text(*v),
                   "a number or an array of " + std::to_string(size) + " numbers");
  }
}

void readOptional(ObjectReader& r, const std::string& key, double& out, const json::Range& range) {
  if (!r.has(key)) return;
  double x = out;
  const std::size_t before = r.log().count();
  r.number(key, x);
  if (r.log().count() == before && json::checkNumber(r.log(), r.path(key), x, range)) out = x;
}

}  // namespace

ControllerFile parseControllerFile(const std::string& text, int n, const std::string& source) {
  ControllerFile cf;
  cf.gains = control::Gains::defaults(n);
  json::ReadLog log;
  Json j;
  if (auto issue = json::parse(text, j)) log.report(issue->path, issue->value, issue->expected);
  if (log.count() == 0) {
    ObjectReader root(&j, "", log);
    if (root.has("gains")) {
      ObjectReader g = root.object("gains");
      readGain(g, "K_P", cf.gains.K_P, n, kKP);
      readGain(g, "K_D", cf.gains.K_D, n, kKD);
      readGain(g, "K_j", cf.gains.K_j, n, kKj);
      readGain(g, "K_F", cf.gains.K_F, 6, kKF);
      readGain(g, "K_c", cf.gains.K_c, 3, kKc);
    }
    if (root.has("law36")) {
      ObjectReader l = root.object("law36");
      readOptional(l, "kappa_min", cf.law36.kappa_min, {0, 1, false, "the smallest stiffness scale kappa"});
      readOptional(l, "kappa_rate_max", cf.law36.kappa_rate_max, kKappaRate);
      readOptional(l, "kappa_rise_max", cf.law36.kappa_rise_max, kKappaRate);
    }
    root.finish();
  }
  json::throwIfIssues(log, source, "controller file");
  return cf;
}

ControllerFile loadControllerFile(const std::string& path, int n) {
  std::string text;
  if (auto problem = json::readFile(path, "a readable controller JSON file", text)) {
    json::ReadLog log;
    log.report(problem->path, problem->value, problem->expected);
    json::throwIfIssues(log, path, "controller file");
  }
  return parseControllerFile(text, n, path);
}

GainRule gainRule(const model::Morphology& m) {
  GainRule g;
  const model::Robot r = model::toRobot(m);
  g.mass = r.totalMass();
  g.feet = static_cast<int>(r.feet.size());
  if (g.feet == 0) return g;
  const std::vector<Eigen::Isometry3d> pose = model::bodyPoses(r, m.posture);
  std::vector<std::vector<int>> chains;
  std::vector<int> shared(r.jointCount(), 0);
  for (int f = 0; f < g.feet; ++f) {
    chains.push_back(model::footChain(r, f));
    for (int k : chains.back()) ++shared[k];
  }
  for (int f = 0; f < g.feet; ++f) {
    std::vector<int> leg;
    for (int k : chains[f])
      if (shared[k] == 1) leg.push_back(k);
    if (leg.empty()) leg = chains[f];
    if (leg.empty()) continue;  // a foot on the base: no leg
    const int hip_body = r.joint_bodies[leg.front()];
    const model::RobotBody& b = r.bodies[hip_body];
    const Eigen::Vector3d hip =
        (pose[b.parent] * model::transform(b.joint.parent_frame)).translation();
    const model::RobotFoot& foot = r.feet[f];
    const Eigen::Vector3d c(foot.centre[0], foot.centre[1], foot.centre[2]);
    g.leg_length += (pose[foot.body] * c - hip).norm() / g.feet;
    for (int k : leg) g.leg_mass += r.bodies[r.joint_bodies[k]].inertial.mass / g.feet;
  }
  g.K_P = g.mass * kGravity * g.leg_length / (g.feet * kGainRuleSag);
  // Each joint's reflected inertia, from every body beyond it.
  const int n = r.jointCount();
  g.inertia = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < n; ++k) {
    const int jb = r.joint_bodies[k];
    const model::RobotJoint& j = r.bodies[jb].joint;
    const Eigen::Isometry3d J = pose[r.bodies[jb].parent] * model::transform(j.parent_frame);
    const Eigen::Vector3d axis = J.rotation() * Eigen::Vector3d(j.spec.axis[0], j.spec.axis[1],
                                                                j.spec.axis[2]).normalized();
    for (int b = 0; b < static_cast<int>(r.bodies.size()); ++b) {
      int a = b;
      while (a > 0 && a != jb) a = r.bodies[a].parent;
      if (a != jb) continue;  // not beyond joint k
      const model::BodySpec& body = r.bodies[b].inertial;
      if (j.type == model::JointType::prismatic) {
        g.inertia[k] += body.mass;
        continue;
      }
      const Eigen::Vector3d com =
          pose[b] * Eigen::Vector3d(body.com[0], body.com[1], body.com[2]) - J.translation();
      const Eigen::Vector3d perp = com - com.dot(axis) * axis;
      const model::Inertia& i = body.inertia;
      Eigen::Matrix3d I;
      I << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
      const Eigen::Vector3d a_b = pose[b].rotation().transpose() * axis;
      g.inertia[k] += body.mass * perp.squaredNorm() + a_b.dot(I * a_b);
    }
  }
  g.K_D = (2 * kGainRuleDamping * (g.K_P * g.inertia.array()).sqrt()).matrix();
  return g;
}

ControllerFile defaultController(const model::Morphology& m, double control_period) {
  ControllerFile cf;
  cf.gains = control::Gains::defaults(m.jointCount());
  if (m.isRobot()) {
    const GainRule g = gainRule(m);
    // A robot without legs to stand on (no foot, or every foot on the base) keeps them.
    // Rounded to 3 significant digits, for the rows and summaries that print them.
    auto round3 = [](double x) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3g", x);
      return std::strtod(buf, nullptr);
    };
    if (g.K_P > 0 && g.K_D.size() == m.jointCount() && g.K_D.minCoeff() > 0) {
      if (control_period > 0) {
        const double radius = heldDampingRadius(m, g.K_D, control_period, true);
        if (radius > kHeldDampingBound) cf.kd_scale = kHeldDampingBound / radius;
      }
      cf.gains.K_P.setConstant(round3(g.K_P));
      for (int k = 0; k < m.jointCount(); ++k) cf.gains.K_D[k] = round3(cf.kd_scale * g.K_D[k]);
    }
  }
  return cf;
}

namespace {

/// One gain vector: one number when its entries are equal, else [a, b, ...].
template <typename Vec>
std::string vectorText(const Vec& v) {
  bool equal = v.size() > 0;
  for (int i = 1; i < v.size(); ++i) equal = equal && v[i] == v[0];
  if (equal) return json::text(v[0]);
  std::string s = "[";
  for (int i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json::text(v[i]);
  return s + "]";
}

}  // namespace

std::string gainsText(const control::Gains& g, const control::Law36Params& l) {
  std::string s = "K_P " + vectorText(g.K_P) + ", K_D " + vectorText(g.K_D) + ", K_j " +
                  vectorText(g.K_j) + ", K_F " + vectorText(g.K_F) + ", K_c " + vectorText(g.K_c);
  const control::Law36Params d;
  if (l.kappa_min != d.kappa_min || l.kappa_rate_max != d.kappa_rate_max ||
      l.kappa_rise_max != d.kappa_rise_max)
    s += "; law36 kappa_min " + json::text(l.kappa_min) + ", kappa_rate_max " +
         json::text(l.kappa_rate_max) + ", kappa_rise_max " + json::text(l.kappa_rise_max);
  return s;
}

}  // namespace walker::verify
