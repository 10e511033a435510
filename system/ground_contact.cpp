#include <walker/system/ground_contact.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace walker::host {

using SimTK::Real;
using SimTK::SpatialVec;
using SimTK::Vec3;

namespace {

// The quintic step 10x³ - 15x⁴ + 6x⁵ of Simbody's Stribeck curve.
double step5(double x) {
  const double x3 = x * x * x;
  return x3 * (10 + x * (6 * x - 15));
}

// The friction coefficient at slip speed ratio v = |v_t| / v_trans: stiction rising to μ_s
// at v = 1, falling to μ_d at v = 3, plus the viscous part uv v (uv = μ_v v_trans).
double stribeck(double us, double ud, double uv, double v) {
  const double wet = uv * v;
  const double dry = v >= 3 ? ud : v >= 1 ? us - (us - ud) * step5((v - 1) / 2) : us * step5(v);
  return dry + wet;
}

// One sphere against the ground z = h: false when d <= 0 (no contact), else `out` filled
// but for out.sphere and out.body; C, v_C and ω in Ground, kappa = k^(2/3).  The
// expressions follow CompliantContactSubsystem's sphere-on-half-space force term by term
// and in its order of operations, so that the two agree to rounding.
bool sphereOnGround(const ContactModel& model, double kappa, double ground_height, double radius,
                    const Vec3& C, const Vec3& v_C, const Vec3& omega, SphereContact& out) {
  const Real d = radius - (C[2] - ground_height);
  if (!(d > 0)) return false;
  const Vec3 n(0, 0, 1);
  out.depth = d;
  out.point = Vec3(C[0], C[1], ground_height - d / 2);
  out.force = Vec3(0);
  out.potential_energy = out.power_dissipated = 0;

  const Real c = model.dissipation;
  const Real fH = Real(4. / 3.) * kappa * d * std::sqrt(radius * kappa * d);
  const Vec3 vel = v_C + omega % (out.point - C);
  const Real ddot = -SimTK::dot(vel, n);  // the penetration rate
  const Vec3 v_normal = -ddot * n;
  const Vec3 v_tangent = vel - v_normal;
  const Real fHC = fH * Real(1.5) * c * ddot;
  const Real fN = fH + fHC;
  if (fN <= 0) return true;  // pulling apart faster than the contact can push: no force

  Vec3 friction(0);
  Real friction_power = 0;
  const Real slip_sq = v_tangent.normSqr();
  if (slip_sq > SimTK::square(SimTK::SignificantReal)) {
    const Real slip = std::sqrt(slip_sq);
    const Real mu = stribeck(model.static_friction, model.dynamic_friction,
                             model.viscous_friction * model.transition_velocity,
                             slip * (1 / model.transition_velocity));
    const Real f = fN * mu;
    friction = (-f / slip) * v_tangent;
    friction_power = f * slip;
  }
  out.force = fH * n + (fHC * n + friction);
  out.potential_energy = Real(2. / 5.) * fH * d;
  out.power_dissipated = fHC * ddot + friction_power;
  return true;
}

}  // namespace

GroundContact::GroundContact(const SimTK::GeneralForceSubsystem& forces, const ContactModel& model,
                             double ground_height, std::vector<GroundSphere> spheres)
    : forces_(forces), sub_(forces.getMySubsystemIndex()), model_(model),
      kappa_(std::pow(model.stiffness, Real(2. / 3.))), height_(ground_height),
      spheres_(std::move(spheres)) {
  auto reject = [](const std::string& field, double value, const char* expected) {
    throw std::invalid_argument("ground contact: " + field + " = " + std::to_string(value) +
                                ": expected " + expected);
  };
  if (!(model.stiffness > 0 && std::isfinite(model.stiffness))) reject("stiffness", model.stiffness, "> 0");
  if (!(model.dissipation >= 0 && std::isfinite(model.dissipation)))
    reject("dissipation", model.dissipation, ">= 0");
  if (!(model.transition_velocity > 0 && std::isfinite(model.transition_velocity)))
    reject("transition_velocity", model.transition_velocity, "> 0");
  if (!(model.dynamic_friction >= 0 && model.static_friction >= model.dynamic_friction))
    reject("static_friction", model.static_friction, ">= dynamic_friction >= 0");
  if (!(model.viscous_friction >= 0)) reject("viscous_friction", model.viscous_friction, ">= 0");
  if (!std::isfinite(ground_height)) reject("ground_height", ground_height, "finite");
  for (std::size_t i = 0; i < spheres_.size(); ++i)
    if (!(spheres_[i].radius > 0 && std::isfinite(spheres_[i].radius)))
      reject("spheres[" + std::to_string(i) + "].radius", spheres_[i].radius, "> 0");
  // By body, so that each body's pose and velocity are read once per State.
  std::stable_sort(spheres_.begin(), spheres_.end(),
                   [](const GroundSphere& a, const GroundSphere& b) { return a.body < b.body; });
}

void GroundContact::realizeTopology(SimTK::State& s) const {
  z_ = s.allocateZ(sub_, SimTK::Vector(1, 0.0));
  std::vector<SphereContact> none;
  none.reserve(spheres_.size());
  cache_ = s.allocateLazyCacheEntry(sub_, SimTK::Stage::Velocity,
                                    new SimTK::Value<std::vector<SphereContact>>(none));
  // The bodies' handles, once: a lookup by index costs a checked downcast on every call.
  const SimTK::SimbodyMatterSubsystem& matter = forces_.getMultibodySystem().getMatterSubsystem();
  mobods_.clear();
  for (const GroundSphere& g : spheres_) mobods_.push_back(&matter.getMobilizedBody(g.body));
}

void GroundContact::compute(const SimTK::State& s, bool at_rest, std::vector<SphereContact>& out) const {
  out.clear();
  const SimTK::MobilizedBody* last = nullptr;
  const SimTK::Transform* X = nullptr;
  const SpatialVec* V = nullptr;  // read for a touching sphere only
  SphereContact c;
  for (std::size_t i = 0; i < spheres_.size(); ++i) {
    const GroundSphere& g = spheres_[i];
    const SimTK::MobilizedBody* b = mobods_[i];
    if (b != last) {
      X = &b->getBodyTransform(s);
      V = nullptr;
      last = b;
    }
    const Vec3 r = X->R() * g.centre_B;
    const Vec3 C = X->p() + r;
    if (C[2] - height_ >= g.radius) continue;  // above the ground: no contact
    if (!at_rest && !V) V = &b->getBodyVelocity(s);
    const Vec3 omega = V ? (*V)[0] : Vec3(0);
    const Vec3 v_C = V ? (*V)[1] + omega % r : Vec3(0);
    if (!sphereOnGround(model_, kappa_, height_, g.radius, C, v_C, omega, c)) continue;
    c.sphere = static_cast<int>(i);
    c.body = g.body;
    out.push_back(c);
  }
}

const std::vector<SphereContact>& GroundContact::contacts(const SimTK::State& s) const {
  if (!s.isCacheValueRealized(sub_, cache_)) {
    auto& c = SimTK::Value<std::vector<SphereContact>>::updDowncast(s.updCacheEntry(sub_, cache_));
    compute(s, false, c);
    s.markCacheValueRealized(sub_, cache_);
  }
  return SimTK::Value<std::vector<SphereContact>>::downcast(s.getCacheEntry(sub_, cache_));
}

double GroundContact::potentialEnergy(const SimTK::State& s) const {
  double pe = 0;
  if (s.getSystemStage() >= SimTK::Stage::Velocity) {
    for (const SphereContact& c : contacts(s)) pe += c.potential_energy;
    return pe;
  }
  std::vector<SphereContact> at_rest;
  compute(s, true, at_rest);
  for (const SphereContact& c : at_rest) pe += c.potential_energy;
  return pe;
}

double GroundContact::dissipatedEnergy(const SimTK::State& s) const { return s.getZ(sub_)[z_]; }

void GroundContact::calcForce(const SimTK::State& s, SimTK::Vector_<SpatialVec>& body_forces,
                              SimTK::Vector_<Vec3>&, SimTK::Vector&) const {
  for (const SphereContact& c : contacts(s)) {
    // F at P: the force, and its moment about the body origin.
    const Vec3 arm = c.point - mobods_[c.sphere]->getBodyOriginLocation(s);
    body_forces[c.body] += SpatialVec(arm % c.force, c.force);
  }
}

Real GroundContact::calcPotentialEnergy(const SimTK::State& s) const { return potentialEnergy(s); }

void GroundContact::realizeAcceleration(const SimTK::State& s) const {
  double loss = 0;
  for (const SphereContact& c : contacts(s)) loss += c.power_dissipated;
  s.updZDot(sub_)[z_] = loss;
}

}  // namespace walker::host
