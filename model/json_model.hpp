// Internal to model/: the JSON pieces and the semantic rules that the two kinds of model
// file share, the walker morphology (model/morphology_read.cpp and its other files,
// morphology_internal.hpp) and the general robot (model/robot_file.cpp).  Reading is stage
// 1, the rules stage 2 (see morphology_read.cpp).
#pragma once

#include <array>
#include <initializer_list>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <walker/core/json_reader.hpp>
#include <walker/model/robot.hpp>

namespace walker::model::detail {

constexpr double kMinAxisNorm = 1e-12;        ///< shorter axes are "zero"
constexpr double kUnitAxisTolerance = 1e-12;  ///< | |axis| - 1 | allowed for a unit axis
constexpr double kInertiaTolerance = 1e-9;    ///< relative, for the triangle inequality
constexpr double kUnbounded = std::numeric_limits<double>::infinity();

/// The static Hertz penetration [m] of a sphere of radius `radius` pressed onto a plane
/// by `force` with the effective modulus `stiffness`: (3 F / (4 E* sqrt(R)))^(2/3).
double hertzPenetration(double force, double radius, double stiffness);

std::string text(const Vec3& v);
std::string text(const Inertia& i);
/// "a", "b" for messages.
std::string joinQuoted(const std::vector<std::string>& names);
double norm(const Vec3& v);
/// Scales a finite, non-zero axis that is not already of unit length (within
/// kUnitAxisTolerance, kept bit for bit so that files round-trip) to unit length.
void normaliseAxis(Vec3& a);

/// The inertia components with their JSON keys, for reading, writing and checking.
std::array<std::pair<const char*, double Inertia::*>, 6> inertiaFields();

// Reading (stage 1)
void readInertia(json::ObjectReader& parent, const std::string& key, Inertia& out);
/// The mass, com and inertia keys of a body.
void readBody(json::ObjectReader& r, BodySpec& body);
/// The torque_limit and speed_limit keys of a joint.
void readActuator(json::ObjectReader& r, JointSpec& joint);
void readContact(json::ObjectReader& root, Contact& c);
void readGround(json::ObjectReader& root, Ground& g);
/// The "posture" object: one number per name in `names`, nothing else, into `out` (sized
/// to names).  With namesKnown false (a name could not be read) it only taints the path.
void readPosture(json::ObjectReader& root, const std::vector<std::string>& names,
                 bool namesKnown, std::vector<double>& out);

// Writing
json::Json toJsonValue(const Vec3& v);
json::Json toJsonValue(const Inertia& in);
void writeBody(json::Json& j, const BodySpec& b);
void writeActuator(json::Json& j, const JointSpec& js);
json::Json postureJson(const std::vector<std::string>& names, const std::vector<double>& q);
json::Json contactJson(const Contact& c);

/// The semantic rules on values read (stage 2): each problem is named by the JSON path of
/// the offending value; a rule whose inputs are at or below a path tainted by reading is
/// skipped, so a missing or mistyped value is reported once.
class Rules {
 public:
  explicit Rules(const json::ReadLog* log) : log_(log) {}

  /// Reports a problem at `path` unless it or any of `also` (other inputs of the
  /// rule) is tainted by a reading problem.
  void report(const std::string& path, std::string value, std::string expected,
              std::initializer_list<std::string> also = {});
  bool tainted(const std::string& path) const { return log_ && log_->isTainted(path); }

  /// Reports a non-finite value; returns whether it is finite.
  bool finite(const std::string& path, double x);
  bool finite(const std::string& path, const Vec3& v);
  /// A finite x in `range`; returns whether it is.
  bool inRange(const std::string& path, double x, const json::Range& range);
  /// A finite x in (0, max] ([0, max] for nonNegative); returns whether it is.  `unit`
  /// names the bound's unit in the message.
  bool positive(const std::string& path, double x, double max = kUnbounded, const char* unit = "");
  void nonNegative(const std::string& path, double x, double max = kUnbounded,
                   const char* unit = "");
  /// A finite x with |x| <= max.
  void within(const std::string& path, double x, double max, const char* unit);
  /// Finite coordinates within ±limits::kMaxLength.
  void position(const std::string& path, const Vec3& v);
  void nonEmpty(const std::string& path, const std::string& s);
  /// A non-empty safe name (core/safe_name.hpp): names become CSV columns, file names and
  /// plot labels.
  void name(const std::string& path, const std::string& s);
  /// A unit axis (the loader normalises non-zero axes; code must give unit ones).
  void unitAxis(const std::string& path, const Vec3& axis);
  /// Finite components, positive definite, the triangle inequality; with a valid `mass`
  /// (> 0, at most limits::kMaxBodyMass) also |I_ab| <= mass · kMaxLength².
  void inertia(const std::string& path, const Inertia& in, double mass = 0);
  /// mass in (0, kMaxBodyMass], com within ±kMaxLength, a physical inertia, at path/mass,
  /// path/com, path/inertia.
  void body(const std::string& path, const BodySpec& b);
  /// Finite limits with lower < upper at `limitsPath` ([lower, upper]).
  void limits(const std::string& limitsPath, double lower, double upper);
  /// limits(), and then each within ±max (limits::kMaxAngle for an angle, kMaxLength for
  /// a prismatic joint's travel); `unit` names the bound.
  void jointLimits(const std::string& limitsPath, double lower, double upper, double max,
                   const char* unit);
  /// A robot joint's frame: path/xyz within ±kMaxLength, path/rpy within ±kMaxAngle.
  void origin(const std::string& path, const Origin& o);
  /// Valid UTF-8 text (a description: JSON text must be).
  void utf8(const std::string& path, const std::string& s);
  /// The whole weight on one foot of radius `radius` presses it in by less than
  /// limits::kMaxFootPenetration × radius (Hertz, with the effective modulus
  /// `stiffness`, at /contact/stiffness).  Skipped unless mass, radius and stiffness are
  /// in range.
  void footPenetration(const std::string& radiusPath, double radius, double mass, double stiffness);
  /// The derived total mass at most limits::kMaxTotalMass (when every body's mass is in
  /// range: `usable`).
  void totalMass(double total, bool usable);
  /// torque_limit in (0, kMaxTorque] and speed_limit in (0, kMaxSpeed] at
  /// path/torque_limit, path/speed_limit.
  void actuator(const std::string& path, const JointSpec& j);
  /// Every joint's posture value (at /posture/<name>) within its limits (whose path is in
  /// limitsPaths, for the taint rule).  posture and joints have the same size or the size
  /// is reported.
  void posture(const std::vector<double>& q, const std::vector<const JointSpec*>& joints,
               const std::vector<std::string>& limitsPaths);
  void contact(const Contact& c);

  std::vector<JsonIssue>& issues() { return issues_; }

 private:
  const json::ReadLog* log_;
  std::vector<JsonIssue> issues_;
};

}  // namespace walker::model::detail
