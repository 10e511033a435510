// URDF import (see urdf_import.hpp).  Two passes over the same text: TinyXML (which urdfdom
// itself uses) for what urdfdom does not keep or silently defaults (the file order of the
// joints, whether an attribute is present, whether a link has two parents), then urdfdom
// for the values (poses, axes, limits, inertials, collision spheres).
#include <walker/model/urdf_import.hpp>
#include <walker/model/urdf_importer.hpp>

#include <console_bridge/console.h>

#include <sstream>

#include <walker/io/files.hpp>
#include <walker/model/json_model.hpp>

namespace walker::model {
namespace urdf_detail {
namespace {

/// urdfdom reports through console_bridge: keep its messages for our error, off stderr.
class CaptureLog : public console_bridge::OutputHandler {
 public:
  CaptureLog() { console_bridge::useOutputHandler(this); }
  ~CaptureLog() override { console_bridge::restorePreviousOutputHandler(); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

}  // namespace

UrdfImport Importer::run(const std::string& text) {
  if (text.size() > kMaxUrdfBytes)
    fail("<document>", "<" + std::to_string(text.size()) + " bytes of text>",
         "at most " + std::to_string(kMaxUrdfBytes) + " bytes of URDF");
  const XmlScan scan = xmlDepth(text);
  if (scan.deepest > kMaxUrdfDepth)
    fail("line " + std::to_string(scan.first_too_deep),
         "<elements nested " + std::to_string(scan.deepest) + " levels deep (level " +
             std::to_string(kMaxUrdfDepth + 1) + " opens on this line)>",
         "XML elements nested at most " + std::to_string(kMaxUrdfDepth) + " levels deep");
  if (scan.declaration)
    fail("line " + std::to_string(scan.declaration),
         "<an <?xml ...?> declaration inside an element>",
         "an XML declaration only before the <robot> element");
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  if (doc.Error())
    fail("line " + std::to_string(doc.ErrorRow()) + ", column " + std::to_string(doc.ErrorCol()),
         "<" + std::string(doc.ErrorDesc()) + ">", "well-formed XML");
  const TiXmlElement* robot = doc.RootElement();
  if (!robot || std::strcmp(robot->Value(), "robot") != 0)
    fail("<document>", robot ? "<" + std::string(robot->Value()) + ">" : "<empty>",
         "a <robot> element");
  checkSize(robot);
  readXml(robot);
  checkTree();
  for (const XmlJoint& j : joints_) checkJoint(j);
  for (const auto& [name, e] : links_) checkInertial(name, e);
  throwIfIssues();

  urdf::ModelInterfaceSharedPtr model;
  {
    CaptureLog capture;
    model = urdf::parseURDF(text);
    if (!model) fail("<robot>", "<urdfdom: " + capture.messages + ">", "a URDF that urdfdom reads");
  }
  UrdfImport out;
  out.model.name = !opt_.name.empty() ? opt_.name
                   : robot->Attribute("name") && *robot->Attribute("name") ? robot->Attribute("name")
                                                                            : "imported";
  if (!isSafeName(out.model.name))
    fail(opt_.name.empty() ? "<robot name>" : "--name", quote(out.model.name),
         std::string("a name of ") + kSafeNameRule);
  Robot& r = out.model.body.emplace<Robot>();
  build(*model, r);
  feet(*model, r);
  throwIfIssues();
  out.model.posture = posture(r);
  out.model.contact = opt_.contact;
  out.model.ground = opt_.ground;
  out.model.description = description();
  throwIfIssues();
  validate(out.model);
  out.notes = std::move(notes_);
  return out;
}

void Importer::report(std::string path, std::string value, std::string expected) {
  issues_.push_back({std::move(path), std::move(value), std::move(expected)});
}
[[noreturn]] void Importer::fail(std::string path, std::string value, std::string expected) {
  report(std::move(path), std::move(value), std::move(expected));
  throw MorphologyError(source_, issues_);
}
void Importer::throwIfIssues() {
  if (!issues_.empty()) throw MorphologyError(source_, issues_);
}

std::string Importer::description() const {
  std::ostringstream d;
  d << "Imported by walker model import-urdf from " << json::replaceInvalidUtf8(source_) << ": "
    << links_.size() << " links, " << joints_.size() << " joints";
  if (!merged_.empty()) {
    d << "; fixed joints merged into their parents:";
    for (const std::string& j : merged_) d << " " << j;
  }
  int shapes = 0;
  for (const auto& s : shapes_) shapes += static_cast<int>(s.size());
  d << "; " << shapes << " box, cylinder and sphere shapes kept";
  if (meshes_ > 0) d << ", " << meshes_ << " meshes left out";
  d << ".";
  return d.str();
}

/// The Robot's own rules, with paths into the file turned into the URDF's element names.
void Importer::validate(const Morphology& m) {
  for (JsonIssue issue : validateMorphology(m)) {
    const std::string p = issue.path;
    auto index = [&](std::size_t from) { return std::stoul(p.substr(from, p.find('/', from) - from)); };
    if (p.rfind("/feet/", 0) == 0)
      issue.path = "--feet " + quote(opt_.feet.at(index(6)));
    else if (p.rfind("/posture/", 0) == 0)
      issue.path = "--posture " + quote(p.substr(9));
    else if (p.rfind("/bodies/", 0) == 0) {
      const std::size_t end = p.find('/', 8);
      const std::size_t i = std::stoul(p.substr(8, end - 8));
      const std::string rest = end == std::string::npos ? "" : p.substr(end);
      const RobotBody& b = m.robot().bodies.at(i);
      issue.path = rest.rfind("/joint", 0) == 0 ? jointPath(b.joint.spec.name) + rest.substr(6)
                                                : linkPath(b.name) + " (merged body)" + rest;
    }
    issues_.push_back(std::move(issue));
  }
  throwIfIssues();
}

}  // namespace urdf_detail

UrdfImport importUrdf(const std::string& urdf_text, const UrdfImportOptions& options,
                      const std::string& source) {
  return urdf_detail::Importer(options, source).run(urdf_text);
}

UrdfImport importUrdfFile(const std::string& path, const UrdfImportOptions& options) {
  std::string text;
  try {
    text = io::readRegularFile(path, kMaxUrdfBytes);
  } catch (const io::ReadError& e) {
    if (e.kind() == io::ReadError::Kind::too_large)
      throw MorphologyError(
          path, {{"", "<a file of " + std::to_string(e.size()) + " bytes>",
                  "a URDF file of at most " + std::to_string(kMaxUrdfBytes) + " bytes"}});
    throw MorphologyError(path, {{"", "<cannot read the file: " + e.why() + ">",
                                  "a readable URDF file (a regular file)"}});
  }
  return importUrdf(text, options, path);
}

}  // namespace walker::model
