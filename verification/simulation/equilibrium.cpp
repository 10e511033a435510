#include <walker/verification/simulation/equilibrium.hpp>

#include <walker/verification/simulation/simulation.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace walker::verify {
namespace {

using SimTK::Stage;
using SimTK::State;

/// One coordinate of the solve: a base rotation about Ground's x or y, the base's height,
/// or a joint; `u` is its row of the generalized forces.
struct Coordinate {
  enum class Kind { roll, pitch, height, joint } kind;
  int u = 0;
  SimTK::QIndex q;  ///< joints only
};

class Problem {
 public:
  Problem(const host::ControllerHost& host, State& s, const EquilibriumOptions& o)
      : host_(host), sys_(host.system()), s_(s) {
    const SimTK::SimbodyMatterSubsystem& matter = sys_.matter();
    sys_.system.realize(s_, Stage::Position);
    const SimTK::MobilizedBody& base = matter.getMobilizedBody(sys_.base);
    const int b0 = base.getFirstUIndex(s_);
    if (!base.isLocked(s_)) {
      if (o.base_rotation) {
        coords_.push_back({Coordinate::Kind::roll, b0 + 0, {}});
        coords_.push_back({Coordinate::Kind::pitch, b0 + 1, {}});
      }
      if (o.base_height) coords_.push_back({Coordinate::Kind::height, b0 + 5, {}});
    }
    if (o.joints)
      for (const host::ActuatedJoint& j : sys_.joints) {
        const SimTK::MobilizedBody& mb = matter.getMobilizedBody(j.body);
        if (mb.isLocked(s_)) continue;
        coords_.push_back({Coordinate::Kind::joint, static_cast<int>(mb.getFirstUIndex(s_)),
                           mb.getFirstQIndex(s_)});
      }
    if (coords_.empty())
      throw std::invalid_argument(
          "solveEquilibrium: no coordinate to solve for (the base locked or held and the "
          "joints held)");
    X0_ = base.getBodyTransform(s_);
    q0_ = s_.getQ();
    udot0_ = SimTK::Vector(s_.getNU(), 0.0);
  }

  int size() const { return static_cast<int>(coords_.size()); }

  /// Puts x (offsets of the problem's coordinates from the pose at construction; the other
  /// coordinates stay as the State has them) into the State, at rest, and returns the
  /// generalized forces of the solved rows.
  Eigen::VectorXd residual(const Eigen::VectorXd& x) {
    set(x);
    return rowsAt();
  }

  /// The generalized forces of the solved rows at the State as it is, at rest.
  Eigen::VectorXd rowsAt() {
    s_.updU() = 0;
    const SimTK::MultibodySystem& system = sys_.system;
    host_.initialize(s_);
    system.realize(s_, Stage::Dynamics);
    sys_.matter().calcResidualForceIgnoringConstraints(
        s_, system.getMobilityForces(s_, Stage::Dynamics),
        system.getRigidBodyForces(s_, Stage::Dynamics), udot0_, res_);
    Eigen::VectorXd r(size());
    for (int i = 0; i < size(); ++i) r[i] = res_[coords_[i].u];
    return r;
  }

 private:
  void set(const Eigen::VectorXd& x) {
    SimTK::Rotation R = X0_.R();
    SimTK::Vec3 p = X0_.p();
    bool base = false;
    for (int i = 0; i < size(); ++i) {
      const Coordinate& c = coords_[i];
      switch (c.kind) {
        case Coordinate::Kind::roll: R = SimTK::Rotation(x[i], SimTK::XAxis) * R; base = true; break;
        case Coordinate::Kind::pitch: R = SimTK::Rotation(x[i], SimTK::YAxis) * R; base = true; break;
        case Coordinate::Kind::height: p[2] += x[i]; base = true; break;
        case Coordinate::Kind::joint: s_.updQ()[c.q] = q0_[c.q] + x[i]; break;
      }
    }
    if (base)
      sys_.matter().getMobilizedBody(sys_.base).setQToFitTransform(s_, SimTK::Transform(R, p));
    s_.updU() = 0;
  }

  const host::ControllerHost& host_;
  const host::LeggedSystem& sys_;
  State& s_;
  std::vector<Coordinate> coords_;
  SimTK::Transform X0_;
  SimTK::Vector q0_, udot0_, res_;
};

double maxNorm(const Eigen::VectorXd& r) { return r.size() ? r.cwiseAbs().maxCoeff() : 0.0; }

}  // namespace

namespace {

/// Newton's method on f(x) = 0 from x = 0 (x the offsets of `k` coordinates), with a
/// forward-difference Jacobian and backtracking; where Newton's step does not reduce |f|,
/// Levenberg-damped steps.  Leaves f evaluated last at the solution.
struct Solve {
  bool converged = false;
  int iterations = 0;
  double residual = 0;  ///< max |f| at the end
  std::string message;
};
Solve newton(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, int k, double tol,
             const EquilibriumOptions& o) {
  Solve out;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(k);
  Eigen::VectorXd r = f(x);
  double norm = r.norm();
  double mu = -1;
  Eigen::MatrixXd J(k, k);
  for (out.iterations = 0; out.iterations < o.max_iterations; ++out.iterations) {
    if (!std::isfinite(norm)) {
      out.message = "the residual is not finite";
      break;
    }
    if (maxNorm(r) < tol) {
      out.converged = true;
      break;
    }
    for (int i = 0; i < k; ++i) {
      Eigen::VectorXd xi = x;
      xi[i] += o.step;
      J.col(i) = (f(xi) - r) / o.step;
    }
    bool accepted = false;
    auto attempt = [&](const Eigen::VectorXd& dx) {
      const Eigen::VectorXd r_new = f(x + dx);
      const double n_new = r_new.norm();
      if (!(std::isfinite(n_new) && n_new < norm)) return false;
      x += dx;
      r = r_new;
      norm = n_new;
      return true;
    };
    const Eigen::VectorXd step = -J.colPivHouseholderQr().solve(r);
    for (double alpha = 1; alpha > 1e-3 && !accepted && step.allFinite(); alpha /= 2)
      accepted = attempt(alpha * step);
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    if (mu < 0) mu = 1e-9 * JtJ.trace() / k;
    for (int tries = 0; tries < 30 && !accepted; ++tries) {
      Eigen::MatrixXd A = JtJ;
      A.diagonal().array() += mu;
      accepted = attempt(-A.ldlt().solve(g));
      mu = accepted ? std::max(mu / 4, 1e-15 * JtJ.trace() / k) : mu * 8;
    }
    if (!accepted) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "no step reduced the residual %.3g (a foot leaving the ground, or no "
                    "equilibrium near the start)", maxNorm(r));
      out.message = buf;
      break;
    }
  }
  r = f(x);  // leaves the State at the solution
  out.residual = maxNorm(r);
  if (!out.converged && maxNorm(r) < tol) out.converged = true;
  if (!out.converged && out.message.empty())
    out.message = "not converged in " + std::to_string(o.max_iterations) +
                  " iterations (residual " + std::to_string(out.residual) + ")";
  return out;
}

}  // namespace

EquilibriumResult solveEquilibrium(const host::ControllerHost& host, State& s,
                                   const EquilibriumOptions& o) {
  const host::LeggedSystem& sys = host.system();
  const double tol = o.tolerance * sys.totalMass() * sys.gravity;
  const SimTK::Vector q_start = s.getQ();
  Solve solve;
  {
    Problem p(host, s, o);
    solve = newton([&](const Eigen::VectorXd& x) { return p.residual(x); }, p.size(), tol, o);
  }
  // Soft joints on stiff feet make the joint-and-base problem badly scaled: a joint step
  // that sags the legs moves the feet by more than their penetration.  Then the base is
  // re-seated on its feet (its roll, pitch and height solved) inside every evaluation, and
  // Newton's method runs over the joints alone, whose residual is then smooth.
  const bool base_free = !sys.matter().getMobilizedBody(sys.base).isLocked(s);
  if (!solve.converged && o.joints && base_free && (o.base_rotation || o.base_height)) {
    s.updQ() = q_start;
    EquilibriumOptions joints_only = o, base_only = o;
    joints_only.base_rotation = joints_only.base_height = false;
    base_only.joints = false;
    Problem outer(host, s, joints_only);
    std::string inner_failure;
    auto f = [&](const Eigen::VectorXd& x) {
      outer.residual(x);  // the joints; the base stays where the last seat left it
      Problem inner(host, s, base_only);
      const Solve seat =
          newton([&](const Eigen::VectorXd& y) { return inner.residual(y); }, inner.size(), tol, o);
      if (!seat.converged && inner_failure.empty()) inner_failure = seat.message;
      return outer.rowsAt();
    };
    solve = newton(f, outer.size(), tol, o);
    if (!solve.converged && !inner_failure.empty())
      solve.message += "; re-seating the base: " + inner_failure;
  }
  EquilibriumResult out;
  out.converged = solve.converged;
  out.iterations = solve.iterations;
  out.residual = solve.residual;
  out.message = solve.message;
  const control::Measurement& m = host.measurement(s);
  out.min_foot_load = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m.footCount(); ++i) {
    const double fz = m.foot_force(2, i);
    out.feet_loaded += fz > 0;
    out.min_foot_load = std::min(out.min_foot_load, fz);
  }
  return out;
}

RunSpec equilibriumSpec(const RunSpec& spec) {
  RunSpec eq = spec;
  eq.tier = Tier::ideal;  // no sensor models: exact measurement, as at rest they agree
  eq.mode = host::Mode::continuous;
  eq.pss = control::PssForm::regularized;  // at rest no form injects anything
  eq.torque_limits = spec.torque_limits || spec.tier == Tier::realistic;
  eq.integrator.reset();
  return eq;
}

RunSetup equilibriumSetup(const RunSpec& spec, int joint_count) {
  RunSetup setup = runSetup(equilibriumSpec(spec), joint_count);
  if (spec.tier == Tier::realistic) setup.host.torque_scale = spec.torque_scale;
  return setup;
}

namespace {

// max |M u̇| at the State with u = 0 (the generalized-force residual of a rest), rigid feet:
// u̇ is the constrained one, the reactions in it.
double restResidual(const host::ControllerHost& host, const State& x) {
  const host::LeggedSystem& sys = host.system();
  sys.system.realize(x, Stage::Acceleration);
  SimTK::Vector f;
  sys.matter().multiplyByM(x, x.getUDot(), f);
  double r = 0;
  for (int i = 0; i < f.size(); ++i) r = std::max(r, std::abs(f[i]));
  return r;
}

}  // namespace

EquilibriumResult rigidFeetEquilibrium(const model::Morphology& morph, const RunSpec& spec,
                                       State& s, const EquilibriumOptions& options) {
  EquilibriumResult r;
  const double tol = options.tolerance * morph.totalMass() * kGravity;
  if (host::feedsContactForces(spec.law)) {
    // The set point, at rest: with the least-norm static reactions the host starts from,
    // K_P e = 0 balances every row (docs/theory.md section 8.1).  Its residual from the
    // law itself, sampled (the only mode it runs in on rigid feet).
    RunSpec sampled = equilibriumSpec(spec);
    sampled.mode = host::Mode::sampled;
    const RunSetup setup = runSetup(sampled, morph.jointCount());
    sim::Simulation sim(morph, setup.host, setup.sim, setup.mechanics);
    State x = sim.initialState();
    sim.model().applyMechanics(x);
    sim.host().initialize(x);
    r.residual = restResidual(sim.host(), x);
    s.updQ() = x.getQ();
    s.updU() = 0;
  } else {
    // Newton's method on the constraint manifold: at u = 0 the constrained u̇(q) must
    // vanish.  The moves are the null space of the Balls' 3k x n_u velocity Jacobian
    // (the speeds that keep every centre still), mapped to q̇ by N and put back on the
    // manifold by System::projectQ; the Jacobian of u̇ over them by forward differences,
    // solved in the least-squares sense, with backtracking on max |M u̇|.
    const RunSetup setup = equilibriumSetup(spec, morph.jointCount());
    sim::Simulation sim(morph, setup.host, setup.sim, setup.mechanics);
    State x = sim.initialState();
    sim.model().applyMechanics(x);
    sim.host().initialize(x);
    const SimTK::MultibodySystem& system = sim.model().system();
    const SimTK::SimbodyMatterSubsystem& matter = sim.model().matter();
    const int nu = x.getNU();
    auto udot = [&](const State& y) {
      system.realize(y, Stage::Acceleration);
      const SimTK::Vector& a = y.getUDot();
      Eigen::VectorXd v(nu);
      for (int i = 0; i < nu; ++i) v[i] = a[i];
      return v;
    };
    auto move = [&](State& y, const Eigen::VectorXd& du) {
      SimTK::Vector u(nu), qdot;
      for (int i = 0; i < nu; ++i) u[i] = du[i];
      system.realize(y, Stage::Position);
      matter.multiplyByN(y, false, u, qdot);
      y.updQ() += qdot;
      system.realize(y, Stage::Time);
      system.projectQ(y, 1e-10);
      system.realize(y, Stage::Velocity);
    };
    r.residual = restResidual(sim.host(), x);
    for (r.iterations = 0; r.iterations < options.max_iterations && !(r.residual < tol);
         ++r.iterations) {
      system.realize(x, Stage::Position);
      SimTK::Array_<SimTK::MobilizedBodyIndex> bodies;
      SimTK::Array_<SimTK::Vec3> stations;
      for (const auto& f : sim.model().feet()) bodies.push_back(f.body), stations.push_back(f.centre_B);
      SimTK::Matrix Js;
      matter.calcStationJacobian(x, bodies, stations, Js);
      Eigen::MatrixXd J(Js.nrow(), nu);
      for (int a = 0; a < Js.nrow(); ++a)
        for (int b = 0; b < nu; ++b) J(a, b) = Js(a, b);
      const Eigen::MatrixXd T = Eigen::FullPivLU<Eigen::MatrixXd>(J).kernel();
      const Eigen::VectorXd a0 = udot(x);
      Eigen::MatrixXd A(nu, T.cols());
      for (int c = 0; c < T.cols(); ++c) {  // central differences
        State y = x, z = x;
        move(y, options.step * T.col(c));
        move(z, -options.step * T.col(c));
        A.col(c) = (udot(y) - udot(z)) / (2 * options.step);
      }
      const Eigen::VectorXd dx = A.colPivHouseholderQr().solve(-a0);
      const State before = x;
      const double r0 = r.residual, n0 = a0.norm();
      for (double lambda = 1; lambda > 1e-4; lambda /= 2) {
        x = before;
        move(x, lambda * (T * dx));
        x.updU() = 0;
        r.residual = restResidual(sim.host(), x);
        if (udot(x).norm() < n0) break;
      }
      if (!(udot(x).norm() < n0)) {
        x = before;
        r.residual = r0;
        break;
      }
    }
    s.updQ() = x.getQ();
    s.updU() = 0;
  }
  r.converged = r.residual < tol;
  if (!r.converged)
    r.message = "rigid feet: the rest's residual " + std::to_string(r.residual) +
                " N is above " + std::to_string(tol) + " N";
  r.feet_loaded = morph.footCount();  // held: a Ball carries any load
  r.min_foot_load = 0;
  return r;
}

EquilibriumResult equilibriumStart(const model::Morphology& morph, const RunSpec& spec,
                                   const std::vector<double>& joint_offsets, State& s,
                                   const EquilibriumOptions& options) {
  // Rigid feet: joint offsets would break the constraints; only speeds perturb (projected
  // onto the constraints when the run starts).
  if (spec.mechanics == model::Mechanics::rigid_feet)
    return rigidFeetEquilibrium(morph, spec, s, options);
  const RunSetup setup = equilibriumSetup(spec, morph.jointCount());
  sim::Simulation sim(morph, setup.host, setup.sim, setup.mechanics);
  State x = sim.initialState();
  sim.model().applyMechanics(x);
  EquilibriumOptions o = options;
  if (spec.mechanics == model::Mechanics::rotation_locked) o.base_rotation = false;
  EquilibriumResult r = solveEquilibrium(sim.host(), x, o);
  if (r.converged && !joint_offsets.empty()) {
    const auto& joints = sim.model().joints();
    if (joint_offsets.size() != joints.size())
      throw std::invalid_argument("equilibriumStart: " + std::to_string(joint_offsets.size()) +
                                  " joint offsets, the model has " +
                                  std::to_string(joints.size()) + " joints");
    const SimTK::State at_rest = x;
    const bool locked =
        sim.model().matter().getMobilizedBody(sim.host().system().base).isLocked(x);
    // The offsets, then the base re-seated on its feet (a locked base has nothing to
    // re-seat).  Offsets that would lift a foot (a table with one leg short) are halved
    // until every foot stays loaded, at most five times; the scale used is reported.
    for (double scale = 1; scale >= 1.0 / 32; scale /= 2) {
      x = at_rest;
      for (std::size_t k = 0; k < joints.size(); ++k)
        x.updQ()[joints[k].q] = std::clamp(x.getQ()[joints[k].q] + scale * joint_offsets[k],
                                           joints[k].lower, joints[k].upper);
      if (locked) break;
      o.joints = false;
      r = solveEquilibrium(sim.host(), x, o);
      r.offset_scale = scale;
      if (r.converged && r.feet_loaded == sim.model().footCount()) break;
    }
  }
  s.updQ() = x.getQ();
  s.updU() = 0;
  return r;
}

}  // namespace walker::verify
