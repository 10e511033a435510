#include <walker/model/json_model.hpp>

#include <walker/core/constants.hpp>
#include <walker/model/morphology.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace walker::model::detail {

using json::childPath;
using json::Json;
using json::ObjectReader;
using json::ReadLog;
using json::text;

double hertzPenetration(double force, double radius, double stiffness) {
  return std::pow(3.0 * force / (4.0 * stiffness * std::sqrt(radius)), 2.0 / 3.0);
}

std::string text(const Vec3& v) {
  return "[" + text(v[0]) + "," + text(v[1]) + "," + text(v[2]) + "]";
}
std::string text(const Inertia& i) {
  return "{\"ixx\":" + text(i.ixx) + ",\"iyy\":" + text(i.iyy) + ",\"izz\":" + text(i.izz) +
         ",\"ixy\":" + text(i.ixy) + ",\"ixz\":" + text(i.ixz) + ",\"iyz\":" + text(i.iyz) + "}";
}

std::string joinQuoted(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + text(n);
  return s;
}

double norm(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

void normaliseAxis(Vec3& a) {
  const double n = norm(a);
  if (std::isfinite(n) && n >= kMinAxisNorm && std::abs(n - 1) > kUnitAxisTolerance)
    for (double& x : a) x /= n;
}

std::array<std::pair<const char*, double Inertia::*>, 6> inertiaFields() {
  return {{{"ixx", &Inertia::ixx},
           {"iyy", &Inertia::iyy},
           {"izz", &Inertia::izz},
           {"ixy", &Inertia::ixy},
           {"ixz", &Inertia::ixz},
           {"iyz", &Inertia::iyz}}};
}

// ---------------------------------------------------------------------------------
// Reading

void readInertia(ObjectReader& parent, const std::string& key, Inertia& out) {
  const std::size_t before = parent.log().count();
  {
    ObjectReader r = parent.object(key);
    for (const auto& [name, field] : inertiaFields()) r.number(name, out.*field);
  }  // unknown keys are reported here, before the count is compared
  if (parent.log().count() != before) parent.log().taint(parent.path(key));
}

void readBody(ObjectReader& r, BodySpec& body) {
  r.number("mass", body.mass);
  r.vec3("com", body.com);
  readInertia(r, "inertia", body.inertia);
}

void readActuator(ObjectReader& r, JointSpec& joint) {
  r.number("torque_limit", joint.torque_limit);
  r.number("speed_limit", joint.speed_limit);
  if (!r.has("stop")) return;
  ObjectReader stop = r.object("stop");  // both keys optional: absent, the default
  if (stop.has("stiffness")) stop.number("stiffness", joint.stop_stiffness.emplace());
  if (stop.has("dissipation")) stop.number("dissipation", joint.stop_dissipation);
}

void readContact(ObjectReader& root, Contact& contact) {
  ObjectReader c = root.object("contact");
  c.number("stiffness", contact.stiffness);
  c.number("dissipation", contact.dissipation);
  c.number("static_friction", contact.static_friction);
  c.number("dynamic_friction", contact.dynamic_friction);
  c.number("viscous_friction", contact.viscous_friction);
  c.number("transition_velocity", contact.transition_velocity);
}

void readGround(ObjectReader& root, Ground& ground) {
  ObjectReader g = root.object("ground");
  g.number("height", ground.height);
}

void readPosture(ObjectReader& root, const std::vector<std::string>& names, bool namesKnown,
                 std::vector<double>& out) {
  out.assign(names.size(), 0.0);
  const Json* posture = root.get("posture", "an object of joint angles");
  if (!posture) return;
  const std::string path = root.path("posture");
  ReadLog& log = root.log();
  if (!posture->is_object()) {
    log.report(path, text(*posture), "an object of joint angles");
    return;
  }
  if (!namesKnown) {
    log.taint(path);
    return;
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    auto it = posture->find(names[i]);
    if (it == posture->end())
      log.report(childPath(path, names[i]), "<missing>", "a number");
    else
      readNumber(*it, childPath(path, names[i]), log, out[i]);
  }
  for (const auto& item : posture->items())
    if (std::find(names.begin(), names.end(), item.key()) == names.end())
      log.report(childPath(path, item.key()), text(item.value()),
                 "no such key (the posture names every joint: " + joinQuoted(names) + ")");
}

// ---------------------------------------------------------------------------------
// Writing

Json toJsonValue(const Vec3& v) { return Json::array({v[0], v[1], v[2]}); }

Json toJsonValue(const Inertia& in) {
  Json j = Json::object();
  for (const auto& [name, field] : inertiaFields()) j[name] = in.*field;
  return j;
}

void writeBody(Json& j, const BodySpec& b) {
  j["mass"] = b.mass;
  j["com"] = toJsonValue(b.com);
  j["inertia"] = toJsonValue(b.inertia);
}

void writeActuator(Json& j, const JointSpec& js) {
  j["torque_limit"] = js.torque_limit;
  j["speed_limit"] = js.speed_limit;
  if (js.stop_stiffness) j["stop"]["stiffness"] = *js.stop_stiffness;
  if (js.stop_dissipation != kStopDissipation) j["stop"]["dissipation"] = js.stop_dissipation;
}

Json postureJson(const std::vector<std::string>& names, const std::vector<double>& q) {
  Json posture = Json::object();
  for (std::size_t i = 0; i < std::min(names.size(), q.size()); ++i) posture[names[i]] = q[i];
  return posture;
}

Json contactJson(const Contact& c) {
  return {{"stiffness", c.stiffness},
          {"dissipation", c.dissipation},
          {"static_friction", c.static_friction},
          {"dynamic_friction", c.dynamic_friction},
          {"viscous_friction", c.viscous_friction},
          {"transition_velocity", c.transition_velocity}};
}

// ---------------------------------------------------------------------------------
// Rules

void Rules::report(const std::string& path, std::string value, std::string expected,
                   std::initializer_list<std::string> also) {
  if (tainted(path) ||
      std::any_of(also.begin(), also.end(), [&](const auto& p) { return tainted(p); }))
    return;
  issues_.push_back({path, std::move(value), std::move(expected)});
}

bool Rules::finite(const std::string& path, double x) {
  if (std::isfinite(x)) return true;
  report(path, text(x), "a finite number");
  return false;
}

bool Rules::finite(const std::string& path, const Vec3& v) {
  bool ok = true;
  for (std::size_t i = 0; i < 3; ++i) ok = finite(childPath(path, i), v[i]) && ok;
  return ok;
}

bool Rules::inRange(const std::string& path, double x, const json::Range& range) {
  if (!finite(path, x)) return false;
  if (range.contains(x)) return true;
  report(path, text(x), range.expected());
  return false;
}

bool Rules::positive(const std::string& path, double x, double max, const char* unit) {
  return inRange(path, x, {0, max, false, unit});
}

void Rules::nonNegative(const std::string& path, double x, double max, const char* unit) {
  inRange(path, x, {0, max, true, unit});
}

void Rules::within(const std::string& path, double x, double max, const char* unit) {
  inRange(path, x, {-max, max, true, unit});
}

void Rules::position(const std::string& path, const Vec3& v) {
  for (std::size_t i = 0; i < 3; ++i)
    within(childPath(path, i), v[i], model::limits::kMaxLength, "m");
}

void Rules::name(const std::string& path, const std::string& s) {
  if (s.empty())
    nonEmpty(path, s);
  else if (!isSafeName(s))
    report(path, text(s), std::string("a name of ") + kSafeNameRule);
}

void Rules::nonEmpty(const std::string& path, const std::string& s) {
  if (s.empty()) report(path, text(s), "a non-empty string");
}

void Rules::unitAxis(const std::string& path, const Vec3& axis) {
  if (!finite(path, axis)) return;
  const double n = norm(axis);
  if (!(n >= kMinAxisNorm))
    report(path, text(axis), "a non-zero axis (norm >= 1e-12)");
  else if (std::abs(n - 1) > kUnitAxisTolerance)
    report(path, text(axis), "a unit axis");
}

void Rules::inertia(const std::string& path, const Inertia& in, double mass) {
  bool ok = true;
  for (const auto& [name, field] : inertiaFields())
    ok = finite(childPath(path, name), in.*field) && ok;
  if (!ok) return;
  if (mass > 0 && mass <= model::limits::kMaxBodyMass) {
    // A radius of gyration of at most kMaxLength: |I_ab| <= m L^2.
    const double bound = mass * model::limits::kMaxLength * model::limits::kMaxLength;
    for (const auto& [name, field] : inertiaFields())
      if (!(std::abs(in.*field) <= bound)) {
        report(childPath(path, name), text(in.*field),
               "a number in [" + json::bound(-bound) + ", " + json::bound(bound) +
                   "] (kg m^2: mass x (10 m)^2, a radius of gyration of at most 10 m)");
        ok = false;
      }
    if (!ok) return;
  }
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz,  //
      in.ixy, in.iyy, in.iyz,   //
      in.ixz, in.iyz, in.izz;
  const Eigen::Vector3d p =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
  const std::string moments = text(p[0]) + ", " + text(p[1]) + ", " + text(p[2]);  // ascending
  if (!(p[0] > 0))
    report(path, text(in),
           "a positive-definite inertia matrix (principal moments found: " + moments + ")");
  else if (p[0] + p[1] < p[2] * (1 - kInertiaTolerance))
    report(path, text(in),
           "principal moments obeying the triangle inequality I1 + I2 >= I3 (found: " + moments +
               ")");
}

void Rules::body(const std::string& path, const BodySpec& b) {
  const std::string mass_path = childPath(path, "mass");
  const bool mass_ok = positive(mass_path, b.mass, model::limits::kMaxBodyMass, "kg per body");
  position(childPath(path, "com"), b.com);
  inertia(childPath(path, "inertia"), b.inertia, mass_ok && !tainted(mass_path) ? b.mass : 0);
}

void Rules::limits(const std::string& limitsPath, double lower, double upper) {
  const bool lowerFinite = finite(childPath(limitsPath, 0), lower);
  const bool upperFinite = finite(childPath(limitsPath, 1), upper);
  if (lowerFinite && upperFinite && !(lower < upper))
    report(limitsPath, "[" + text(lower) + "," + text(upper) + "]",
           "limits [lower, upper] with lower < upper");
}

void Rules::jointLimits(const std::string& limitsPath, double lower, double upper, double max,
                        const char* unit) {
  limits(limitsPath, lower, upper);
  if (std::isfinite(lower) && std::isfinite(upper) && lower < upper)
    for (std::size_t k = 0; k < 2; ++k)
      within(childPath(limitsPath, k), k == 0 ? lower : upper, max, unit);
}

void Rules::origin(const std::string& path, const Origin& o) {
  position(childPath(path, "xyz"), o.xyz);
  for (std::size_t k = 0; k < 3; ++k)
    within(childPath(childPath(path, "rpy"), k), o.rpy[k], model::limits::kMaxAngle, "rad: 2 pi");
}

void Rules::utf8(const std::string& path, const std::string& s) {
  if (!json::isValidUtf8(s)) report(path, text(s), "valid UTF-8 text");
}

void Rules::footPenetration(const std::string& radiusPath, double radius, double mass,
                            double stiffness) {
  namespace L = model::limits;
  if (!(radius > 0 && radius <= L::kMaxLength && mass > 0 && mass <= L::kMaxTotalMass &&
        stiffness > 0 && stiffness <= L::kMaxStiffness))
    return;
  const double weight = mass * walker::kGravity;
  const double d = hertzPenetration(weight, radius, stiffness);
  const double bound = L::kMaxFootPenetration * radius;
  if (d < bound) return;
  report(radiusPath, text(radius),
         "a foot radius R and a contact stiffness E* (/contact/stiffness " +
             json::bound(stiffness) +
             " Pa) for which the whole weight on this one foot, m g = " + json::bound(mass) +
             " kg x g = " + json::bound(weight) + " N, presses it in by less than " +
             json::bound(L::kMaxFootPenetration) + " R = " + json::bound(bound) +
             " m: Hertz's d = (3 m g / (4 E* sqrt(R)))^(2/3) = " + json::bound(d) +
             " m (a larger radius or a stiffer contact)",
         {"/contact/stiffness"});
}

void Rules::totalMass(double total, bool usable) {
  if (usable && total > model::limits::kMaxTotalMass)
    report("", "<total mass " + text(total) + " kg>",
           "a total mass of at most " + json::bound(model::limits::kMaxTotalMass) + " kg");
}

void Rules::actuator(const std::string& path, const JointSpec& j) {
  positive(childPath(path, "torque_limit"), j.torque_limit, model::limits::kMaxTorque, "N m");
  positive(childPath(path, "speed_limit"), j.speed_limit, model::limits::kMaxSpeed, "rad/s");
  const std::string stop = childPath(path, "stop");
  if (j.stop_stiffness)
    positive(childPath(stop, "stiffness"), *j.stop_stiffness, model::limits::kMaxStopStiffness,
             "N m/rad");
  nonNegative(childPath(stop, "dissipation"), j.stop_dissipation, model::limits::kMaxDamping,
              "s/rad");
}

void Rules::posture(const std::vector<double>& q, const std::vector<const JointSpec*>& joints,
                    const std::vector<std::string>& limitsPaths) {
  if (q.size() != joints.size()) {
    report("/posture", "<" + std::to_string(q.size()) + " angles>",
           std::to_string(joints.size()) + " angles, one per joint");
    return;
  }
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const JointSpec& j = *joints[i];
    const std::string path = childPath("/posture", j.name);
    // Inverted or non-finite limits are reported with the joint; don't pile on.  A joint
    // without limits (continuous: -inf, inf) takes any finite value.
    if (finite(path, q[i]) && !std::isnan(j.lower) && !std::isnan(j.upper) &&
        j.lower < j.upper && !(q[i] >= j.lower && q[i] <= j.upper))
      report(path, text(q[i]),
             "an angle within the joint limits [" + text(j.lower) + ", " + text(j.upper) + "]",
             {limitsPaths.at(i)});
  }
}

void Rules::contact(const Contact& c) {
  namespace L = model::limits;
  positive("/contact/stiffness", c.stiffness, L::kMaxStiffness, "Pa");
  nonNegative("/contact/dissipation", c.dissipation, L::kMaxDamping, "s/m");
  nonNegative("/contact/static_friction", c.static_friction, L::kMaxFriction, "");
  nonNegative("/contact/dynamic_friction", c.dynamic_friction, L::kMaxFriction, "");
  nonNegative("/contact/viscous_friction", c.viscous_friction, L::kMaxDamping, "s/m");
  if (c.dynamic_friction >= 0 && std::isfinite(c.static_friction) && c.static_friction >= 0 &&
      c.static_friction < c.dynamic_friction)
    report("/contact/static_friction", text(c.static_friction),
           "a number >= dynamic_friction (" + text(c.dynamic_friction) + ")",
           {"/contact/dynamic_friction"});
  positive("/contact/transition_velocity", c.transition_velocity, L::kMaxTransitionVelocity,
           "m/s");
}

}  // namespace walker::model::detail
