#include <walker/apps/animate.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <walker/apps/csv.hpp>
#include <walker/controller/laws.hpp>
#include <walker/core/constants.hpp>
#include <walker/io/files.hpp>
#include <walker/model/morphology.hpp>
#include <walker/model/robot.hpp>
#include <walker/verification/simulation/csv_schema.hpp>
#include <walker/verification/simulation/simulation.hpp>

namespace walker::apps {

namespace assets {
extern const char page_html[];  // apps/animate_page.html
extern const char three_js[];   // three.min.js (libjs-three)
extern const char orbit_js[];   // examples/js/controls/OrbitControls.js (libjs-three)
}  // namespace assets

namespace {

namespace fs = std::filesystem;

namespace csv = sim::csv;

/// A body's pose columns (its origin, then its orientation's quaternion, w first) and a
/// foot's force columns, in the order the page reads them.
const csv::Column* const kPose[7] = {&csv::pose_x,  &csv::pose_y,  &csv::pose_z, &csv::pose_qw,
                                     &csv::pose_qx, &csv::pose_qy, &csv::pose_qz};
const csv::Column* const kForce[3] = {&csv::F_x, &csv::F_y, &csv::F_z};
const csv::Column* const kTrunk[3] = {&csv::trunk_x, &csv::trunk_y, &csv::trunk_z};
constexpr const char* kLinks[3] = {"coxa", "femur", "tibia"};
// One colour per leg (cycled), the trunk grey-blue.
constexpr const char* kLegColours[] = {"#d62728", "#ff7f0e", "#2ca02c", "#1f77b4",
                                       "#9467bd", "#8c564b", "#e377c2", "#17becf"};

/// A JSON string literal that is also safe inside a <script> element.
std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += static_cast<char>(c);
    else if (c == '<') out += "\\u003c";
    else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

/// A number with `digits` significant digits, as JSON (non-finite values become 0: the
/// page draws a pose, not a gap, and the CSV reader has already accepted the value).
void appendNumber(std::string& out, double x, int digits) {
  if (!std::isfinite(x)) x = 0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, x);
  out += buf;
}

/// JSON array of the rows of the columns `cols`, interleaved row by row.
std::string interleaved(const Table& tab, const std::vector<std::string>& cols, int digits) {
  std::string out = "[";
  for (std::size_t r = 0; r < tab.rows(); ++r)
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (r || c) out += ',';
      appendNumber(out, tab.col(cols[c])[r], digits);
    }
  return out + "]";
}

std::string vec3(const model::Vec3& v) {
  std::string out = "[";
  for (int a = 0; a < 3; ++a) {
    if (a) out += ',';
    appendNumber(out, v[a], 8);
  }
  return out + "]";
}

/// One body's shape, as JSON, and the foot it carries (tibiae).
struct Shape {
  std::string json;
  bool foot = false;
  double length = 0;
};

/// Every body's shape from the morphology, by its sim::bodyNames() name.
std::map<std::string, Shape> shapes(const model::Morphology& m) {
  std::map<std::string, Shape> out;
  for (const model::TrunkSegment& seg : m.walker().segments)
    out["trunk_" + seg.name] = {"\"shape\":\"box\",\"size\":" + vec3(seg.size) +
                                    ",\"colour\":\"#8da0b6\"",
                                false, 0};
  for (std::size_t l = 0; l < m.walker().legs.size(); ++l)
    for (int j = 0; j < 3; ++j) {
      const model::Link& link = m.walker().legs[l].links[j];
      std::string json = "\"shape\":\"cylinder\",\"length\":";
      appendNumber(json, link.length, 8);
      json += ",\"radius\":";
      appendNumber(json, link.radius, 8);
      json += std::string(",\"colour\":\"") + kLegColours[l % 8] + "\"";
      out[m.walker().legs[l].name + "_" + kLinks[j]] = {json, j == 2, link.length};
    }
  return out;
}

std::string vec3(const Eigen::Vector3d& v) { return vec3(model::Vec3{v.x(), v.y(), v.z()}); }

/// The box of a body's inertia (model::inertiaBox), drawn; none for a body without mass.
std::string inertiaBox(const model::BodySpec& b, const char* colour) {
  const model::InertiaBox box = model::inertiaBox(b);
  if (!box.valid) return "";
  const Eigen::Quaterniond q(box.rotation);
  std::string out = "{\"kind\":\"box\",\"size\":" + vec3(box.size) +
                    ",\"pos\":" + vec3(box.centre) + ",\"quat\":[";
  for (double x : {q.w(), q.x(), q.y(), q.z()}) {
    if (out.back() != '[') out += ',';
    appendNumber(out, x, 8);
  }
  return out + "],\"colour\":\"" + colour + "\"}";
}

/// A shape of the model file (a URDF primitive), placed and turned in the body frame.
std::string modelShape(const model::BodyShape& s, const char* colour) {
  std::string out = std::string("{\"kind\":\"") + model::toString(s.kind) + "\"";
  if (s.kind == model::ShapeKind::box) {
    out += ",\"size\":" + vec3(s.size);
  } else {
    out += ",\"radius\":";
    appendNumber(out, s.radius, 8);
    if (s.kind == model::ShapeKind::cylinder) {
      out += ",\"length\":";
      appendNumber(out, s.length, 8);
    }
  }
  const Eigen::Quaterniond q(model::rotation(s.origin.rpy));
  out += ",\"pos\":" + vec3(s.origin.xyz) + ",\"quat\":[";
  for (double x : {q.w(), q.x(), q.y(), q.z()}) {
    if (out.back() != '[') out += ',';
    appendNumber(out, x, 8);
  }
  return out + "],\"colour\":\"" + colour + "\"}";
}

/// A rod from `from` to `to` in the body frame.
std::string rod(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double radius,
                const char* colour) {
  std::string out = "{\"kind\":\"rod\",\"from\":" + vec3(from) + ",\"to\":" + vec3(to) +
                    ",\"radius\":";
  appendNumber(out, radius, 6);
  return out + ",\"colour\":\"" + colour + "\"}";
}

/// Every body of a general robot, by name: its shapes from the model file (URDF primitives),
/// else the box of its inertia, and rods from its frame's
/// origin to each child's joint and to each foot it carries (the robot's skeleton), coloured
/// by the foot whose chain it is on (the base grey-blue).
std::map<std::string, Shape> robotShapes(const model::Robot& r) {
  const std::size_t n = r.bodies.size();
  std::vector<int> colour(n, -1);  // the foot index whose chain the body is on
  for (std::size_t f = 0; f < r.feet.size(); ++f)
    for (int b = r.feet[f].body; b > 0; b = r.bodies[b].parent)
      if (colour[b] < 0) colour[b] = static_cast<int>(f);
  // The robot's size, for the rods' thickness: its largest joint offset.
  double reach = 0;
  for (std::size_t b = 1; b < n; ++b) {
    const model::Vec3& x = r.bodies[b].joint.parent_frame.xyz;
    reach = std::max(reach, std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]));
  }
  const double radius = std::max(0.08 * reach, 1e-3);
  std::vector<std::vector<std::string>> parts(n);
  auto colourOf = [&](int b) { return b == 0 || colour[b] < 0 ? "#8da0b6" : kLegColours[colour[b] % 8]; };
  for (std::size_t b = 0; b < n; ++b) {
    for (const model::BodyShape& s : r.bodies[b].shapes)
      parts[b].push_back(modelShape(s, colourOf(static_cast<int>(b))));
    if (!r.bodies[b].shapes.empty()) continue;
    const std::string box = inertiaBox(r.bodies[b].inertial, colourOf(static_cast<int>(b)));
    if (!box.empty()) parts[b].push_back(box);
  }
  for (std::size_t b = 1; b < n; ++b) {
    const int p = r.bodies[b].parent;
    const model::Vec3& x = r.bodies[b].joint.parent_frame.xyz;
    parts[p].push_back(rod(Eigen::Vector3d::Zero(), Eigen::Vector3d(x[0], x[1], x[2]), radius,
                           colourOf(static_cast<int>(b))));
  }
  for (const model::RobotFoot& f : r.feet)
    parts[f.body].push_back(rod(Eigen::Vector3d::Zero(),
                                Eigen::Vector3d(f.centre[0], f.centre[1], f.centre[2]), radius,
                                colourOf(f.body)));
  std::map<std::string, Shape> out;
  for (std::size_t b = 0; b < n; ++b) {
    std::string json = "\"parts\":[";
    for (std::size_t k = 0; k < parts[b].size(); ++k) json += (k ? "," : "") + parts[b][k];
    out[r.bodies[b].name] = {json + "]", false, 0};
  }
  return out;
}

/// The feet as the page draws them: the body (an index into `bodies`), the sphere's centre
/// in its frame, its radius, and the CSV name of its force columns (F_<name>_x, ...).
struct FootDrawing {
  std::string name;
  int body = -1;
  model::Vec3 centre{0, 0, 0};
  double radius = 0;
};

std::vector<FootDrawing> feetOf(const model::Morphology& m, const std::vector<std::string>& bodies) {
  auto index = [&](const std::string& name) {
    const auto it = std::find(bodies.begin(), bodies.end(), name);
    return it == bodies.end() ? -1 : static_cast<int>(it - bodies.begin());
  };
  std::vector<FootDrawing> out;
  if (m.isRobot()) {
    for (const model::RobotFoot& f : m.robot().feet)
      out.push_back({f.name, index(m.robot().bodies.at(f.body).name), f.centre, f.radius});
    return out;
  }
  for (const model::Leg& leg : m.walker().legs)
    out.push_back({leg.name, index(leg.name + "_tibia"), {leg.links[2].length, 0, 0},
                   m.walker().foot_radius});
  return out;
}

/// Writes `page` with its placeholders replaced in order; the replacements themselves are
/// never searched.
std::string fill(std::string_view page,
                 const std::vector<std::pair<std::string, const std::string*>>& subs) {
  std::string out;
  std::size_t at = 0;
  for (const auto& [key, value] : subs) {
    const std::size_t k = page.find(key, at);
    if (k == std::string_view::npos)
      throw std::logic_error("animate_page.html has no placeholder " + key);
    out.append(page.substr(at, k - at));
    out += *value;
    at = k + key.size();
  }
  out.append(page.substr(at));
  return out;
}

}  // namespace

std::string morphologyPathFor(const std::string& csv_path) {
  return fs::path(csv_path).replace_extension(".morphology.json").string();
}

int animateRun(const std::string& csv_path, const std::string& html_path, std::ostream& log,
               const AnimateOptions& options) {
  Table tab;
  try {
    tab = readCsv(csv_path);
  } catch (const CsvError& e) {
    log << "walker animate: " << e.what() << "\n";
    return 2;
  }

  const std::string morph_source =
      options.morphology.empty() ? morphologyPathFor(csv_path) : options.morphology;
  if (options.morphology.empty() && !fs::exists(morph_source)) {
    log << "walker animate: " << morph_source << " not found: the body shapes come from the "
        << "run's morphology, which `walker simulate --out " << csv_path
        << "` writes there; or give it with --morphology <preset|file>\n";
    return 2;
  }
  model::Morphology morph;
  try {
    io::refuseOverwritingInputs(html_path, {csv_path, morph_source}, "");
    morph = model::loadMorphology(morph_source);
  } catch (const model::MorphologyError& e) {
    log << "walker animate: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    log << "walker animate: " << e.what() << "\n";
    return 2;
  }

  const std::vector<std::string> bodies = sim::bodyNames(morph);
  const std::vector<FootDrawing> feet = feetOf(morph, bodies);
  std::vector<std::string> wanted = {csv::t.name()};
  for (const csv::Column* c : kTrunk) wanted.push_back(c->name());
  for (const std::string& b : bodies)
    for (const csv::Column* c : kPose) wanted.push_back(c->name(b));
  for (const FootDrawing& f : feet)
    for (const csv::Column* c : kForce) wanted.push_back(c->name(f.name));
  const std::vector<std::string> missing = missingColumns(tab, wanted);
  if (!missing.empty()) {
    std::string list;
    for (std::size_t i = 0; i < missing.size() && i < 12; ++i)
      list += (i ? ", " : "") + missing[i];
    if (missing.size() > 12) list += ", ... (" + std::to_string(missing.size()) + " in all)";
    log << "walker animate: " << csv_path << ": missing column" << (missing.size() > 1 ? "s " : " ")
        << list << " (a trajectory CSV of `walker simulate --out` for the morphology "
        << morph.name << " from " << morph_source << "; columns in README.md)\n";
    return 2;
  }

  // The run, as one JSON object (RUN in the page).
  const std::map<std::string, Shape> shape =
      morph.isRobot() ? robotShapes(morph.robot()) : shapes(morph);
  std::string run = "{\"title\":" + jsonString(fs::path(csv_path).filename().string() + " (" +
                                               morph.name + ")");
  run += ",\"ground_height\":";
  appendNumber(run, morph.ground.height, 8);
  // Arrows: the static load of one foot, m g / feet, is drawn 5 cm long.
  run += ",\"force_scale\":";
  appendNumber(run, 0.05 / (morph.totalMass() * kGravity / static_cast<double>(feet.size())), 6);
  run += ",\"t\":" + interleaved(tab, {csv::t.name()}, 8);
  run += ",\"bodies\":[";
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const Shape& s = shape.at(bodies[b]);
    run += (b ? ",{" : "{") + std::string("\"name\":") + jsonString(bodies[b]) + "," + s.json + "}";
  }
  run += "],\"feet\":[";
  for (std::size_t l = 0; l < feet.size(); ++l) {
    run += l ? ",{" : "{";
    run += "\"leg\":" + jsonString(feet[l].name) + ",\"body\":" + std::to_string(feet[l].body) +
           ",\"centre\":" + vec3(feet[l].centre) + ",\"radius\":";
    appendNumber(run, feet[l].radius, 8);
    run += "}";
  }
  run += "],\"pose\":[";
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    std::vector<std::string> cols;
    for (const csv::Column* c : kPose) cols.push_back(c->name(bodies[b]));
    run += (b ? "," : "") + interleaved(tab, cols, 6);
  }
  run += "],\"force\":[";
  for (std::size_t l = 0; l < feet.size(); ++l) {
    std::vector<std::string> cols;
    for (const csv::Column* c : kForce) cols.push_back(c->name(feet[l].name));
    run += (l ? "," : "") + interleaved(tab, cols, 5);
  }
  run += "],\"trunk\":" +
         interleaved(tab, {csv::trunk_x.name(), csv::trunk_y.name(), csv::trunk_z.name()}, 6);
  // (36)'s stiffness state, where the run's law is (36) (a column of its own outputs).
  if (tab.has(control::law36_output::kappa))
    run += ",\"kappa\":" + interleaved(tab, {control::law36_output::kappa}, 5);
  run += "}";

  const std::string three(assets::three_js), orbit(assets::orbit_js);
  const std::string page = fill(assets::page_html, {{"@THREE_JS@", &three},
                                                    {"@ORBIT_JS@", &orbit},
                                                    {"@RUN_JSON@", &run}});
  try {
    io::writeFileAtomically(html_path, page);
  } catch (const io::WriteError& e) {
    log << "walker animate: " << e.what() << "\n";
    return 2;
  }
  log << "wrote " << html_path << " (" << tab.rows() << " frames, " << bodies.size()
      << " bodies, " << page.size() / 1024 << " KiB; open it in a browser, no network needed)\n";
  return 0;
}

}  // namespace walker::apps
