#include <walker/system/legged_system.hpp>

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace walker::host {

double LeggedSystem::totalMass() const {
  double m = 0;
  for (const BodyMass& b : bodies) m += b.mass;
  return m;
}

double contactPotentialEnergy(const LeggedSystem& sys, const SimTK::State& s) {
  double pe = sys.ground_contact ? sys.ground_contact->potentialEnergy(s) : 0.0;
  for (int i = 0; i < sys.contact.getNumContactForces(s); ++i)
    pe += sys.contact.getContactForce(s, i).getPotentialEnergy();
  return pe;
}

double contactDissipatedEnergy(const LeggedSystem& sys, const SimTK::State& s) {
  const bool subsystem = sys.contact.getTrackDissipatedEnergy();
  if (!subsystem && !sys.ground_contact) return kNaN;
  return (subsystem ? sys.contact.getDissipatedEnergy(s) : 0.0) +
         (sys.ground_contact ? sys.ground_contact->dissipatedEnergy(s) : 0.0);
}

std::vector<BodyMass> movingBodies(const SimTK::SimbodyMatterSubsystem& matter) {
  std::vector<BodyMass> out;
  for (SimTK::MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
    const SimTK::MassProperties& mp = matter.getMobilizedBody(b).getDefaultMassProperties();
    out.push_back({b, mp.getMass(), mp.getMassCenter()});
  }
  return out;
}

namespace {

[[noreturn]] void reject(const std::string& field, const std::string& value,
                         const std::string& expected) {
  throw std::invalid_argument("legged system: " + field + " = " + value + ": expected " + expected);
}

std::string str(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

}  // namespace

void validate(const LeggedSystem& s) {
  const SimTK::SimbodyMatterSubsystem& matter = s.matter();
  const int nb = matter.getNumBodies();
  auto body = [&](const std::string& field, SimTK::MobilizedBodyIndex b) {
    if (!b.isValid() || b <= 0 || b >= nb)
      reject(field, b.isValid() ? std::to_string(int(b)) : "invalid",
             "a moving body of the system, 1.." + std::to_string(nb - 1));
  };
  body("base", s.base);
  const SimTK::MobilizedBody& base = matter.getMobilizedBody(s.base);
  if (!SimTK::MobilizedBody::Free::isInstanceOf(base) ||
      base.getParentMobilizedBody().getMobilizedBodyIndex() != SimTK::GroundIndex)
    reject("base", std::to_string(int(s.base)), "a MobilizedBody::Free on Ground");
  if (s.joints.empty()) reject("joints", "[]", "at least one actuated joint");
  if (s.feet.empty()) reject("feet", "[]", "at least one foot");
  if (s.posture.size() != s.joints.size())
    reject("posture size", std::to_string(s.posture.size()),
           "the joint count " + std::to_string(s.joints.size()));
  std::set<int> actuated;
  for (std::size_t k = 0; k < s.joints.size(); ++k) {
    const ActuatedJoint& j = s.joints[k];
    const std::string f = "joints[" + std::to_string(k) + "]";
    body(f + ".body", j.body);
    if (j.body == s.base) reject(f + ".body", std::to_string(int(j.body)), "not the base");
    if (!actuated.insert(int(j.body)).second)
      reject(f + ".body", std::to_string(int(j.body)), "a mobilizer not listed before");
    if (!(j.torque_limit > 0)) reject(f + ".torque_limit", str(j.torque_limit), "> 0");
    if (!(j.speed_limit > 0)) reject(f + ".speed_limit", str(j.speed_limit), "> 0");
    if (!(j.lower <= j.upper)) reject(f + ".lower", str(j.lower), "<= upper " + str(j.upper));
    if (!std::isfinite(s.posture[k])) reject("posture[" + std::to_string(k) + "]", str(s.posture[k]), "finite");
  }
  for (std::size_t i = 0; i < s.feet.size(); ++i) {
    const std::string f = "feet[" + std::to_string(i) + "]";
    body(f + ".body", s.feet[i].body);
    if (!(s.feet[i].radius > 0 && std::isfinite(s.feet[i].radius)))
      reject(f + ".radius", str(s.feet[i].radius), "> 0");
  }
  if (s.ground_contact)
    for (std::size_t i = 0; i < s.ground_contact->spheres().size(); ++i)
      body("ground_contact.spheres[" + std::to_string(i) + "].body", s.ground_contact->spheres()[i].body);
  if (!s.foot_constraints.empty() && s.foot_constraints.size() != s.feet.size())
    reject("foot_constraints size", std::to_string(s.foot_constraints.size()),
           "0 (compliant feet) or one per foot: " + std::to_string(s.feet.size()));
  for (std::size_t i = 0; i < s.foot_constraints.size(); ++i) {
    const std::string f = "foot_constraints[" + std::to_string(i) + "]";
    const SimTK::ConstraintIndex c = s.foot_constraints[i];
    if (!c.isValid() || c >= matter.getNumConstraints())
      reject(f, c.isValid() ? std::to_string(int(c)) : "invalid", "a constraint of the system");
    const SimTK::Constraint& con = matter.getConstraint(c);
    if (!SimTK::Constraint::Ball::isInstanceOf(con))
      reject(f, std::to_string(int(c)), "a Constraint::Ball");
    const auto& ball = SimTK::Constraint::Ball::downcast(con);
    if (ball.getBody1MobilizedBodyIndex() != SimTK::GroundIndex ||
        ball.getBody2MobilizedBodyIndex() != s.feet[i].body)
      reject(f, std::to_string(int(c)), "a Ball from Ground (body 1) to feet[" +
                                            std::to_string(i) + "]'s body (body 2)");
  }
  std::set<int> listed;
  for (std::size_t i = 0; i < s.bodies.size(); ++i) {
    const std::string f = "bodies[" + std::to_string(i) + "]";
    body(f + ".body", s.bodies[i].body);
    if (!listed.insert(int(s.bodies[i].body)).second)
      reject(f + ".body", std::to_string(int(s.bodies[i].body)), "a body not listed before");
    if (!(s.bodies[i].mass >= 0 && std::isfinite(s.bodies[i].mass)))
      reject(f + ".mass", str(s.bodies[i].mass), ">= 0");
  }
  if (!(s.totalMass() > 0)) reject("total mass", str(s.totalMass()), "> 0");
  if (static_cast<int>(listed.size()) != nb - 1)
    reject("bodies size", std::to_string(listed.size()),
           "every moving body once: " + std::to_string(nb - 1) + " (movingBodies() lists them)");
  if (!(s.gravity > 0 && std::isfinite(s.gravity))) reject("gravity", str(s.gravity), "> 0");
  if (!std::isfinite(s.ground_height)) reject("ground_height", str(s.ground_height), "finite");
}

}  // namespace walker::host
