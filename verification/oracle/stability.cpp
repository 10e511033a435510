#include <walker/verification/oracle/stability.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <walker/core/constants.hpp>

namespace walker::verify {
namespace {

using SimTK::Stage;
using SimTK::State;

/// The linearization's coordinates of a State: their u index, and how a position offset
/// is applied (a base rotation about Ground's axis, a base translation, a joint q).
struct Coordinates {
  struct C {
    enum class Kind { rotation, translation, joint } kind;
    int axis = 0;  ///< base coordinates: x, y, z
    int u = 0;
    SimTK::QIndex q;
    std::string name;
  };
  std::vector<C> list;      ///< every coordinate, with its speed
  std::vector<int> pos;     ///< those whose position is part of the state
  SimTK::Transform X0;  ///< the base at the equilibrium
  SimTK::Vector q0;

  /// `symmetric`: the flat ground's symmetries (the base's horizontal translation and its
  /// yaw) have no position coordinate: nothing depends on them.
  Coordinates(const host::LeggedSystem& sys, const State& s, bool base_rotation, bool symmetric) {
    const SimTK::SimbodyMatterSubsystem& matter = sys.matter();
    const SimTK::MobilizedBody& base = matter.getMobilizedBody(sys.base);
    const int b0 = base.getFirstUIndex(s);
    static const char* const axes[] = {"x", "y", "z"};
    if (!base.isLocked(s)) {
      if (base_rotation)
        for (int a = 0; a < 3; ++a)
          list.push_back({C::Kind::rotation, a, b0 + a, {}, std::string("base_r") + axes[a]});
      for (int a = 0; a < 3; ++a)
        list.push_back({C::Kind::translation, a, b0 + 3 + a, {}, std::string("base_t") + axes[a]});
    }
    for (const host::ActuatedJoint& j : sys.joints) {
      const SimTK::MobilizedBody& mb = matter.getMobilizedBody(j.body);
      if (mb.isLocked(s)) continue;
      list.push_back({C::Kind::joint, 0, static_cast<int>(mb.getFirstUIndex(s)),
                      mb.getFirstQIndex(s), j.name});
    }
    for (int i = 0; i < size(); ++i) {
      const C& c = list[i];
      const bool neutral = (c.kind == C::Kind::rotation && c.axis == 2) ||
                           (c.kind == C::Kind::translation && c.axis < 2);
      if (!(symmetric && neutral)) pos.push_back(i);
    }
    X0 = base.getBodyTransform(s);
    q0 = s.getQ();
  }
  int size() const { return static_cast<int>(list.size()); }
  int positions() const { return static_cast<int>(pos.size()); }

  /// Positions ξ (of `pos`) and speeds η (of `list`) into the State (the other speeds zero).
  void set(const host::LeggedSystem& sys, const Eigen::VectorXd& xi, const Eigen::VectorXd& eta,
           State& s) const {
    s.updQ() = q0;
    SimTK::Rotation R = X0.R();
    SimTK::Vec3 p = X0.p();
    bool base_moved = false;
    for (int j = 0; j < positions(); ++j) {
      const int i = pos[j];
      const C& c = list[i];
      if (c.kind == C::Kind::rotation) {
        R = SimTK::Rotation(xi[j], SimTK::CoordinateAxis(c.axis)) * R;
        base_moved = true;
      } else if (c.kind == C::Kind::translation) {
        p[c.axis] += xi[j];
        base_moved = true;
      } else {
        s.updQ()[c.q] += xi[j];
      }
    }
    if (base_moved)
      sys.matter().getMobilizedBody(sys.base).setQToFitTransform(s, SimTK::Transform(R, p));
    s.updU() = 0;
    for (int i = 0; i < size(); ++i) s.updU()[list[i].u] = eta[i];
  }
};

LinearMode mode(const std::complex<double>& lambda, const Eigen::VectorXcd& v, int kp,
                const std::vector<std::string>& names) {
  LinearMode m;
  m.eigenvalue = lambda;
  m.growth_rate = lambda.real();
  m.frequency_hz = std::abs(lambda.imag()) / (2 * kPi);
  const int k = static_cast<int>(names.size());
  Eigen::VectorXcd pos = v.head(kp);
  Eigen::Index big = 0;
  if (kp > 0) pos.cwiseAbs().maxCoeff(&big);
  if (kp > 0 && std::abs(pos[big]) > 0) {
    const std::complex<double> c = pos[big];
    pos /= c;
  }
  m.direction = pos.real();
  const Eigen::VectorXcd speed = v.tail(k);
  const double total = speed.squaredNorm();
  std::vector<int> order(k);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return std::norm(speed[a]) > std::norm(speed[b]); });
  for (int i = 0; i < std::min(k, 4); ++i)
    if (total > 0) m.shape.emplace_back(names[order[i]], std::norm(speed[order[i]]) / total);
  return m;
}

}  // namespace

Linearization linearize(const host::ControllerHost& host, const State& equilibrium,
                        const LinearizeOptions& o) {
  if (host.options().mode != host::Mode::continuous)
    throw std::invalid_argument(
        "linearize: the host is in sampled mode (a discrete-time loop): linearize the law in "
        "continuous mode");
  if (host.options().sensing)
    throw std::invalid_argument("linearize: the host has sensor models (the realistic tier)");
  const host::LeggedSystem& sys = host.system();
  State s = equilibrium;
  host.initialize(s);
  const Coordinates c(sys, s, o.base_rotation, o.ground_symmetry);
  const int k = c.size(), kp = c.positions();
  if (k == 0) throw std::invalid_argument("linearize: no free coordinate");
  auto udot = [&](const Eigen::VectorXd& xi, const Eigen::VectorXd& eta) {
    c.set(sys, xi, eta, s);
    sys.system.realize(s, Stage::Acceleration);
    Eigen::VectorXd a(k);
    for (int i = 0; i < k; ++i) a[i] = s.getUDot()[c.list[i].u];
    return a;
  };
  Linearization lin;
  for (const auto& x : c.list) lin.coordinates.push_back(x.name);
  for (int i : c.pos) lin.positions.push_back(lin.coordinates[i]);
  // x = (ξ, η): ξ̇ = S η (S picks the speeds of the position coordinates), η̇ = u̇.
  const int n = kp + k;
  lin.A = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < kp; ++j) lin.A(j, kp + c.pos[j]) = 1;
  const Eigen::VectorXd xi0 = Eigen::VectorXd::Zero(kp), eta0 = Eigen::VectorXd::Zero(k);
  const double h = o.step;
  for (int j = 0; j < kp; ++j) {
    Eigen::VectorXd d = xi0;
    d[j] = h;
    lin.A.block(kp, j, k, 1) = (udot(d, eta0) - udot(-d, eta0)) / (2 * h);
  }
  for (int i = 0; i < k; ++i) {
    Eigen::VectorXd d = eta0;
    d[i] = h;
    lin.A.block(kp, kp + i, k, 1) = (udot(xi0, d) - udot(xi0, -d)) / (2 * h);
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(lin.A);
  if (es.info() != Eigen::Success)
    throw std::runtime_error("linearize: the eigenvalue solver did not converge");
  for (int i = 0; i < n; ++i)
    lin.modes.push_back(mode(es.eigenvalues()[i], es.eigenvectors().col(i), kp, lin.coordinates));
  std::stable_sort(lin.modes.begin(), lin.modes.end(), [](const LinearMode& a, const LinearMode& b) {
    return a.growth_rate > b.growth_rate;
  });
  return lin;
}

const LinearMode& Linearization::dominant() const {
  for (const LinearMode& m : modes)
    if (std::abs(m.growth_rate) >= kNeutralRate) return m;
  return modes.front();
}

int Linearization::neutralCount() const {
  int n = 0;
  for (const LinearMode& m : modes) n += std::abs(m.growth_rate) < kNeutralRate;
  return n;
}

std::string Linearization::verdict() const {
  if (modes.front().growth_rate >= kNeutralRate) return "unstable";
  return neutralCount() == 0 ? "stable" : "stable up to neutral modes";
}

void displace(const host::ControllerHost& host, const Linearization& lin,
              const Eigen::VectorXd& direction, double scale, State& s) {
  const host::LeggedSystem& sys = host.system();
  sys.system.realize(s, Stage::Position);
  auto has = [&](const char* name) {
    return std::find(lin.coordinates.begin(), lin.coordinates.end(), name) != lin.coordinates.end();
  };
  const bool symmetric = has("base_tx") && std::find(lin.positions.begin(), lin.positions.end(),
                                                     "base_tx") == lin.positions.end();
  const Coordinates c(sys, s, has("base_rx"), symmetric);
  if (c.positions() != direction.size())
    throw std::invalid_argument("displace: a direction of " + std::to_string(direction.size()) +
                                " positions, the State has " + std::to_string(c.positions()));
  c.set(sys, scale * direction, Eigen::VectorXd::Zero(c.size()), s);
}

}  // namespace walker::verify
