// Tests of model/urdf: the URDF of each preset is read back with urdfdom and compared
// with the morphology it came from (links, inertials, joints, origins, axes, limits,
// foot spheres).
#include <boost/test/unit_test.hpp>

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <map>
#include <set>

#include <walker/model/morphology.hpp>
#include <walker/model/urdf.hpp>

using namespace walker::model;

namespace {

const std::vector<std::string> kPresets{"mammal", "arachnid"};

urdf::ModelInterfaceSharedPtr parse(const Morphology& m) {
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(toUrdf(m));
  BOOST_TEST_REQUIRE(model.get() != nullptr, "urdfdom rejected the URDF");
  return model;
}

void checkInertial(const urdf::ModelInterface& model, const std::string& link,
                   const BodySpec& body) {
  BOOST_TEST_CONTEXT("link " << link) {
    const urdf::LinkConstSharedPtr l = model.getLink(link);
    BOOST_TEST_REQUIRE(l.get() != nullptr);
    BOOST_TEST_REQUIRE(l->inertial.get() != nullptr);
    const urdf::Inertial& in = *l->inertial;
    // Printed in round-trip form: read back exactly.
    BOOST_TEST(in.mass == body.mass);
    BOOST_TEST(in.origin.position.x == body.com[0]);
    BOOST_TEST(in.origin.position.y == body.com[1]);
    BOOST_TEST(in.origin.position.z == body.com[2]);
    BOOST_TEST(in.ixx == body.inertia.ixx);
    BOOST_TEST(in.iyy == body.inertia.iyy);
    BOOST_TEST(in.izz == body.inertia.izz);
    BOOST_TEST(in.ixy == body.inertia.ixy);
    BOOST_TEST(in.ixz == body.inertia.ixz);
    BOOST_TEST(in.iyz == body.inertia.iyz);
  }
}

/// Joint `name`: revolute, parent/child links, origin, axis and limits.
void checkJoint(const urdf::ModelInterface& model, const JointSpec& spec, const std::string& parent,
                const std::string& child, const Vec3& xyz, double yaw) {
  BOOST_TEST_CONTEXT("joint " << spec.name) {
    const urdf::JointConstSharedPtr j = model.getJoint(spec.name);
    BOOST_TEST_REQUIRE(j.get() != nullptr);
    BOOST_TEST(j->type == urdf::Joint::REVOLUTE);
    BOOST_TEST(j->parent_link_name == parent);
    BOOST_TEST(j->child_link_name == child);
    const urdf::Pose& o = j->parent_to_joint_origin_transform;
    BOOST_TEST(o.position.x == xyz[0]);
    BOOST_TEST(o.position.y == xyz[1]);
    BOOST_TEST(o.position.z == xyz[2]);
    double roll, pitch, yawRead;
    o.rotation.getRPY(roll, pitch, yawRead);
    BOOST_TEST(std::abs(roll) < 1e-12);
    BOOST_TEST(std::abs(pitch) < 1e-12);
    BOOST_TEST(std::abs(yawRead - yaw) < 1e-12);
    BOOST_TEST(j->axis.x == spec.axis[0]);
    BOOST_TEST(j->axis.y == spec.axis[1]);
    BOOST_TEST(j->axis.z == spec.axis[2]);
    BOOST_TEST_REQUIRE(j->limits.get() != nullptr);
    BOOST_TEST(j->limits->lower == spec.lower);
    BOOST_TEST(j->limits->upper == spec.upper);
    BOOST_TEST(j->limits->effort == spec.torque_limit);
    BOOST_TEST(j->limits->velocity == spec.speed_limit);
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(presets_parse_with_urdfdom) {
  for (const std::string& name : kPresets) {
    BOOST_TEST_CONTEXT("preset " << name) {
      const Morphology m = preset(name);
      const auto model = parse(m);
      BOOST_TEST(model->getName() == name);
      BOOST_TEST(model->getRoot()->name == "trunk_middle");

      // 3 trunk links + 3 per leg, with the morphology's masses.
      std::vector<urdf::LinkSharedPtr> links;
      model->getLinks(links);
      BOOST_TEST(links.size() == 3 + 3 * m.walker().legs.size());
      double mass = 0;
      for (const auto& l : links) mass += l->inertial ? l->inertial->mass : 0.0;
      BOOST_TEST(std::abs(mass - 1.2) < 1e-12);
      // The rear and front links' frames sit at their trunk joints (URDF rotates a link
      // about its own origin): their inertials are shifted by -child_point.
      for (const TrunkSegment& s : m.walker().segments) {
        BodySpec body = s.body;
        for (const TrunkJoint& tj : m.walker().trunk_joints)
          if (tj.child == s.name)
            for (int a = 0; a < 3; ++a) body.com[a] = s.body.com[a] - tj.child_point[a];
        checkInertial(*model, "trunk_" + s.name, body);
      }
      const char* suffix[3] = {"_coxa", "_femur", "_tibia"};
      for (const Leg& leg : m.walker().legs)
        for (int k = 0; k < 3; ++k) checkInertial(*model, leg.name + suffix[k], leg.links[k].body);

      // 14 revolute joints, named as the morphology's.
      BOOST_TEST(model->joints_.size() == 14u);
      std::set<std::string> names;
      for (const auto& [jn, j] : model->joints_) {
        names.insert(jn);
        BOOST_TEST(j->type == urdf::Joint::REVOLUTE);
      }
      const auto expected = m.jointNames();
      BOOST_TEST(names == std::set<std::string>(expected.begin(), expected.end()),
                 boost::test_tools::per_element());

      for (const TrunkJoint& tj : m.walker().trunk_joints)
        checkJoint(*model, tj.joint, "trunk_middle", "trunk_" + tj.child, tj.parent_point, 0.0);
      for (const Leg& leg : m.walker().legs) {
        Vec3 mount = leg.mount_position;  // in the segment's link frame
        for (const TrunkJoint& tj : m.walker().trunk_joints)
          if (tj.child == leg.segment)
            for (int a = 0; a < 3; ++a) mount[a] = leg.mount_position[a] - tj.child_point[a];
        checkJoint(*model, leg.joints[0], "trunk_" + leg.segment, leg.name + "_coxa", mount,
                   leg.mount_yaw);
        checkJoint(*model, leg.joints[1], leg.name + "_coxa", leg.name + "_femur",
                   {leg.links[0].length, 0, 0}, 0.0);
        checkJoint(*model, leg.joints[2], leg.name + "_femur", leg.name + "_tibia",
                   {leg.links[1].length, 0, 0}, 0.0);
      }
    }
  }
}

// Each tibia carries the foot sphere, at its distal end, as its only collision geometry.
BOOST_AUTO_TEST_CASE(foot_spheres) {
  for (const std::string& name : kPresets) {
    const Morphology m = preset(name);
    const auto model = parse(m);
    std::vector<urdf::LinkSharedPtr> links;
    model->getLinks(links);
    int spheres = 0;
    for (const auto& l : links) {
      BOOST_TEST_CONTEXT("link " << l->name) {
        const bool tibia =
            l->name.size() > 6 && l->name.compare(l->name.size() - 6, 6, "_tibia") == 0;
        BOOST_TEST(l->collision_array.size() == (tibia ? 1u : 0u));
        for (const auto& c : l->collision_array) {
          BOOST_TEST_REQUIRE(c->geometry->type == urdf::Geometry::SPHERE);
          BOOST_TEST(std::static_pointer_cast<urdf::Sphere>(c->geometry)->radius == m.walker().foot_radius);
          BOOST_TEST(c->origin.position.x == 0.09);  // the stand-in tibia length
          BOOST_TEST(c->origin.position.y == 0.0);
          BOOST_TEST(c->origin.position.z == 0.0);
          ++spheres;
        }
      }
    }
    BOOST_TEST(spheres == 4);
  }
}

// Names that need XML escaping still give a well-formed document.
BOOST_AUTO_TEST_CASE(names_are_escaped) {
  Morphology m = preset("mammal");
  m.name = "a<b & \"c\"";
  const auto model = parse(m);
  BOOST_TEST(model->getName() == m.name);
}

// Numbers that do not print short read back bit for bit.
BOOST_AUTO_TEST_CASE(awkward_numbers_read_back_exactly) {
  Morphology m = preset("arachnid");
  m.walker().legs[0].links[0].body.mass = 0.1 + 0.2;
  m.walker().legs[1].mount_position = {1.0 / 3.0, -1e-300, -0.0};
  m.walker().segments[2].body.inertia.ixz = -1e-9 / 7;
  m.walker().trunk_joints[1].joint.lower = std::nextafter(-0.6, 0.0);
  const auto model = parse(m);
  BOOST_TEST(model->getLink("RR_coxa")->inertial->mass == 0.1 + 0.2);
  const urdf::Vector3& p = model->getJoint("FR_hip_yaw")->parent_to_joint_origin_transform.position;
  BOOST_TEST(p.x == 1.0 / 3.0 - m.walker().trunk_joints[1].child_point[0]);  // FR is on the front link
  BOOST_TEST(p.y == -1e-300);
  BOOST_TEST(model->getLink("trunk_front")->inertial->ixz == -1e-9 / 7);
  BOOST_TEST(model->getJoint("trunk_front")->limits->lower == std::nextafter(-0.6, 0.0));
}
