// What the files of the URDF import (urdf_import.hpp) share; not installed, not an API.
//
// The import is one job a file:
//   urdf_import.cpp         reading the text (the XML checks first, then urdfdom), the
//                           issues and notes reported, importUrdf and importUrdfFile
//   urdf_import_checks.cpp  the checks of the XML that urdfdom does not make: depth, size,
//                           names, the tree, each joint's and inertial's elements
//   urdf_import_build.cpp   building the Robot: frames, fixed links merged into their
//                           bodies, inertias, shapes, feet, the posture
#pragma once

#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

#include <map>
#include <string>
#include <vector>

#include <walker/core/json_reader.hpp>
#include <walker/model/urdf_import.hpp>

namespace walker::model::urdf_detail {

using Isometry = Eigen::Isometry3d;

inline std::string quote(const std::string& s) { return json::text(s); }
inline std::string linkPath(const std::string& name) { return "link " + quote(name); }
inline std::string jointPath(const std::string& name) { return "joint " + quote(name); }

/// How deep the elements of XML text nest, found by a scan that does not parse it, for a
/// limit that must hold before TinyXML (whose parser recurses once per level) sees the text.
/// An element's opening tag ('<' and a letter, '_' or a byte >= 0x7F, as TinyXML tells
/// one) goes a level down unless it ends in "/>", "</" up; comments (to "-->"), CDATA (to
/// "]]>") and quoted attribute values are skipped, as TinyXML skips them; anything else
/// after '<' ("<!DOCTYPE", "<?pi", "<1") ends at its first '>', where TinyXML ends it.  The
/// one construct TinyXML reads differently, an XML declaration (its quoted values may hold
/// '>'), is refused inside an element.  So the count is at least the depth TinyXML reaches.
struct XmlScan {
  int deepest = 0;
  int first_too_deep = 0;  ///< the line where level kMaxUrdfDepth + 1 opens, or 0
  int declaration = 0;     ///< the line of a "<?xml" inside an element, or 0
};
XmlScan xmlDepth(const std::string& t);

struct XmlJoint {
  std::string name, type, parent, child;
  const TiXmlElement* element;
};

class Importer {
 public:
  Importer(const UrdfImportOptions& opt, std::string source)
      : opt_(opt), source_(std::move(source)) {}

  // The import (urdf_import.cpp).
  UrdfImport run(const std::string& text);

 private:
  void report(std::string path, std::string value, std::string expected);
  [[noreturn]] void fail(std::string path, std::string value, std::string expected);
  void throwIfIssues();
  std::string description() const;
  void validate(const Morphology& m);

  // The XML: names, file order, presence of what urdfdom would default
  // (urdf_import_checks.cpp).
  void checkSize(const TiXmlElement* robot);
  void readXml(const TiXmlElement* robot);
  void checkTree();
  void checkJoint(const XmlJoint& j);
  void checkInertial(const std::string& name, const TiXmlElement* link);

  // The Robot: depth-first from the root, fixed joints merged (urdf_import_build.cpp).
  struct Part {  // a link's mass properties in its body's frame
    double m;
    Eigen::Vector3d c;
    Eigen::Matrix3d I;  // about c
  };
  void build(const urdf::ModelInterface& model, Robot& r);
  void visit(const urdf::ModelInterface& model, Robot& r, const std::string& root);
  int addBody(Robot& r, const std::string& link, int parent, const urdf::Joint* j,
              const Isometry& X_PJ);
  void placeLink(const urdf::ModelInterface& model, const std::string& link, int body,
                 const Isometry& X_BL);
  void placeShapes(const urdf::Link& l, int body, const Isometry& X_BL);
  void feet(const urdf::ModelInterface& model, Robot& r);
  std::vector<double> posture(const Robot& r);

  const UrdfImportOptions& opt_;
  std::string source_;
  std::vector<JsonIssue> issues_;
  std::vector<std::string> notes_;
  std::map<std::string, const TiXmlElement*> links_;
  std::vector<std::string> link_order_;
  std::vector<XmlJoint> joints_;
  std::string root_;
  std::map<std::string, int> body_of_;
  std::map<std::string, Isometry> frame_in_body_;
  std::vector<std::vector<Part>> parts_;
  std::vector<std::vector<BodyShape>> shapes_;  // per body, in its frame
  int meshes_ = 0;                                // meshes seen (not kept)
  std::vector<std::vector<std::string>> body_links_;
  std::vector<std::string> merged_, clamped_;
};

}  // namespace walker::model::urdf_detail
