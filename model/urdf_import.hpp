// URDF import: a URDF robot as a model file of kind "robot" (model/robot.hpp), for every
// command that takes a morphology.
//
// Rules:
//  - The floating base is the URDF's root link.  Revolute, continuous and prismatic joints
//    become joints (Simbody mobilizers); fixed joints are merged into their parent: the
//    child's mass, centre of mass and inertia are added to the parent body's (parallel-axis
//    theorem, inertias turned into the body's axes), and whatever hangs off the child
//    hangs off the parent at the composed pose.  Floating and planar joints, and mimic
//    joints, are refused.
//  - Joint numbering: the URDF's joints depth-first from the root, the children of a link
//    in the order their joints appear in the file (fixed joints skipped).
//  - Each foot is a sphere: the named link's own first sphere <collision> (as walker's
//    URDF export writes it), else a sphere of foot_radius at the link's origin.  A foot
//    link may be one merged by a fixed joint.
//  - Meshes, visuals, transmissions, Gazebo tags and joint dynamics are ignored.
//  - What urdfdom would silently default is refused, naming the element: a movable joint
//    without <axis xyz> (urdfdom: (1, 0, 0)) or with a zero axis; <limit> without lower or
//    upper (urdfdom: 0) on a revolute or prismatic joint, or without effort or velocity > 0
//    on any movable joint (the torque and speed limits); an <inertial> without <mass
//    value> or <inertia> (urdfdom 3.0 logs and goes on with zeros), or with a non-number; a
//    negative mass; a link that is the child of two joints (a closed loop, which urdfdom
//    resolves by keeping the last); a cycle; more than one root.  A link on a movable joint
//    needs mass: an <inertial> on it or on a link fixed to it.  Links fixed to others may
//    omit <inertial> (frames for sensors or feet).
// Problems are collected, not just the first, each named by its element (e.g. joint
// "FL_knee" <axis>) and thrown as one MorphologyError.
//
// Limits, checked before the text is parsed or the tree walked: the file is a regular
// file of at most kMaxUrdfBytes; elements nest at most kMaxUrdfDepth deep (counted by a
// scan of the text before TinyXML, whose parser recurses once per level, sees it); at most
// limits::kMaxBodies <link> and limits::kMaxJoints <joint> elements; link, joint and robot
// names are safe names (core/safe_name.hpp: they become CSV columns).  The tree is walked
// without recursion.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <walker/model/morphology.hpp>

namespace walker::model {

/// The largest URDF file read [bytes]: 16 MiB (a URDF of 257 links with inline meshes
/// is far smaller).
constexpr std::uintmax_t kMaxUrdfBytes = std::uintmax_t(16) << 20;
/// The deepest element nesting accepted (<robot><link><visual><geometry><mesh> is 5).
constexpr int kMaxUrdfDepth = 64;

struct UrdfImportOptions {
  std::vector<std::string> feet;    ///< link names, in foot order (at least one)
  double foot_radius = 0;           ///< sphere radius for a foot link without one [m]; 0: none
  std::string name;                 ///< the model's name; empty: the URDF robot's
  Contact contact;                  ///< the foot-ground contact (the caller's defaults)
  Ground ground;
  /// Standing joint values by joint name; a joint not named stands at 0, or at its nearer
  /// limit when 0 is outside its limits.
  std::vector<std::pair<std::string, double>> posture;
};

struct UrdfImport {
  Morphology model;                 ///< kind "robot", valid
  std::vector<std::string> notes;   ///< what the import did that a user should know
};

/// Imports URDF XML text; `source` names it in messages.  Throws MorphologyError listing
/// every problem.
UrdfImport importUrdf(const std::string& urdf_text, const UrdfImportOptions& options,
                      const std::string& source = "<urdf>");
/// The same for a file (an unreadable file is a MorphologyError too).
UrdfImport importUrdfFile(const std::string& path, const UrdfImportOptions& options);

}  // namespace walker::model
