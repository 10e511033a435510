#include <walker/apps/model_commands.hpp>

#include <algorithm>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <walker/controller/law_table.hpp>
#include <walker/controller/laws.hpp>
#include <walker/io/files.hpp>
#include <walker/model/simbody/walker_model.hpp>

namespace walker::apps {

void printMorphology(const model::Morphology& m, bool as_json, std::ostream& out) {
  if (as_json) {
    out << model::toJson(m) << "\n";
    return;
  }
  out << "morphology " << m.name << (m.isRobot() ? " (robot)" : "") << ": "
            << m.footCount() << (m.isRobot() ? " feet, " : " legs, ") << m.jointCount()
            << " joints, total mass " << m.totalMass() << " kg\n";
  out << "  " << m.description << "\n  bodies:\n";
  if (m.isRobot()) {
    const model::Robot& r = m.robot();
    for (const auto& b : r.bodies)
      out << "    " << b.name << "  mass " << b.inertial.mass << " kg"
                << (b.parent < 0 ? ", the floating base"
                                 : ", on " + b.joint.spec.name + " (" +
                                       model::toString(b.joint.type) + ") to " +
                                       r.bodies[b.parent].name)
                << "\n";
  } else {
    for (const auto& s : m.walker().segments)
      out << "    trunk_" << s.name << "  mass " << s.body.mass << " kg, size "
                << s.size[0] << " x " << s.size[1] << " x " << s.size[2] << " m\n";
    static const char* kLinks[3] = {"coxa", "femur", "tibia"};
    for (const auto& l : m.walker().legs)
      for (int j = 0; j < 3; ++j)
        out << "    " << l.name << "_" << kLinks[j] << "  mass " << l.links[j].body.mass
                  << " kg, length " << l.links[j].length << " m\n";
  }
  out << "  joints (" << (m.isRobot() ? "joint numbering" : "paper order")
            << "): number name [lower, upper] rad, torque limit N m, speed limit rad/s, "
               "posture rad\n";
  const auto joints = m.joints();
  for (size_t k = 0; k < joints.size(); ++k)
    out << "    " << std::setw(2) << k + 1 << " " << std::left << std::setw(16)
              << joints[k]->name << std::right << " [" << joints[k]->lower << ", "
              << joints[k]->upper << "]  " << joints[k]->torque_limit << "  "
              << joints[k]->speed_limit << "  " << m.posture[k] << "\n";
  if (m.isRobot()) {
    out << "  feet:\n";
    for (const auto& f : m.robot().feet)
      out << "    " << f.name << "  radius " << f.radius << " m on "
                << m.robot().bodies[f.body].name << " at (" << f.centre[0] << ", " << f.centre[1]
                << ", " << f.centre[2] << ") m\n";
    out << "  contact:";
  } else {
    out << "  foot radius " << m.walker().foot_radius << " m; contact:";
  }
  out << " stiffness " << m.contact.stiffness << " Pa, dissipation " << m.contact.dissipation
            << " s/m, friction " << m.contact.static_friction << "/"
            << m.contact.dynamic_friction << "/" << m.contact.viscous_friction
            << ", transition velocity " << m.contact.transition_velocity << " m/s\n";
}

namespace {

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> items;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) items.push_back(item);
  return items;
}

}  // namespace

int runImportUrdf(ImportArgs a, std::ostream& out) {
  a.options.feet = splitList(a.feet);
  for (const std::string& item : splitList(a.posture)) {
    const auto eq = item.find('=');
    std::size_t used = 0;
    double value = 0;
    try {
      if (eq == std::string::npos) throw std::invalid_argument("no =");
      value = std::stod(item.substr(eq + 1), &used);
      if (used != item.size() - eq - 1) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      throw std::invalid_argument("--posture '" + item + "': expected JOINT=VALUE, e.g. knee=1.2");
    }
    a.options.posture.emplace_back(item.substr(0, eq), value);
  }
  io::refuseOverwritingInputs(a.out, {a.urdf}, "import-urdf");
  const model::UrdfImport imported = model::importUrdfFile(a.urdf, a.options);
  const model::Morphology& m = imported.model;
  // The standing height: the robot lowered, level, in its posture, until its lowest foot
  // touches (and presses in by the static penetration).
  model::WalkerModel wm(m);
  wm.finalize();
  const SimTK::State s = wm.standingState();
  const std::vector<double> gaps = wm.footClearances(s);
  io::writeFileAtomically(a.out, model::toJson(m) + "\n");
  out << std::setprecision(4) << "walker model import-urdf: " << a.urdf << " -> " << a.out
            << "\n  robot " << m.name << ": " << m.robot().bodies.size() << " bodies, "
            << m.jointCount() << " joints, " << m.footCount() << " feet, total mass "
            << m.totalMass() << " kg\n  " << m.description << "\n  joint numbering:";
  const auto names = m.jointNames();
  for (std::size_t k = 0; k < names.size(); ++k) out << " " << k + 1 << "=" << names[k];
  out << "\n";
  for (const std::string& note : imported.notes) out << "  " << note << "\n";
  out << "  standing: floating base origin at z = "
            << wm.base().getBodyOriginLocation(s)[2] - m.ground.height
            << " m over the ground (posture, level base, lowest foot pressed in by "
            << wm.staticPenetration() * 1000 << " mm); foot clearances [mm]:";
  const double lowest = *std::min_element(gaps.begin(), gaps.end());
  int touching = 0;
  for (std::size_t i = 0; i < gaps.size(); ++i) {
    out << " " << wm.feet()[i].name << "=" << (gaps[i] - lowest) * 1000;
    touching += gaps[i] - lowest < 1e-3;
  }
  out << "\n  " << touching << " of " << gaps.size()
            << " feet within 1 mm of the ground in the standing posture"
            << (touching < static_cast<int>(gaps.size())
                    ? " (the others stand off: change the posture with --posture)"
                    : "")
            << "\n";
  return 0;
}

void printLaws(std::ostream& out) {
  // Columns sized to their widest entry; the torque on a second line, indented.
  // Every law of the table (controller/laws/list.hpp, then any a plugin registered), with
  // the help text its file gives and its outputs (its CSV columns of its own).
  struct Row {
    std::string id, eq, kind, literal, accounted, torque, help, outputs;
  };
  std::vector<Row> rows = {{"id", "eq", "kind", "claim (literal)", "claim (accounted)", "", "", ""}};
  for (control::LawId id : control::lawIds()) {
    const control::LawEntry& entry = control::lawEntry(id);
    const control::LawInfo& L = entry.info;
    std::string terms = L.terms;
    if (terms == "(none)") terms.clear();
    else if (terms.size() > 1 && (terms[0] == '+' || terms[0] == '-') && terms[1] != ' ')
      terms.insert(1, " ");
    std::string torque = "tau = K_P e - K_D qdot" + (terms.empty() ? "" : " " + terms);
    if (L.has_pss) torque += std::string(" + v sigma, sigma = ") + L.sigma;
    std::string outputs;  // its CSV columns of its own
    for (const control::LawOutput& o : entry.outputs)
      outputs += (outputs.empty() ? "CSV columns: " : "; ") + std::string(o.name) + " [" + o.unit +
                 "] " + o.meaning;
    rows.push_back({entry.name, L.equation ? std::to_string(L.equation) : "-", L.kind,
                    L.claim.literal, L.claim.accounted, torque, entry.help, outputs});
  }
  std::size_t w[4] = {0, 0, 0, 0};
  for (const Row& r : rows)
    for (const auto& [k, text] : {std::pair<int, const std::string*>{0, &r.id}, {1, &r.eq},
                                  {2, &r.kind}, {3, &r.literal}})
      w[k] = std::max(w[k], text->size());
  for (const Row& r : rows) {
    out << std::left << std::setw(w[0] + 2) << r.id << std::setw(w[1] + 2) << r.eq
              << std::setw(w[2] + 2) << r.kind << std::setw(w[3] + 2) << r.literal << r.accounted
              << std::right << "\n";
    if (!r.torque.empty()) out << std::string(w[0] + 2, ' ') << r.torque << "\n";
    if (!r.help.empty()) out << std::string(w[0] + 2, ' ') << r.help << "\n";
    if (!r.outputs.empty()) out << std::string(w[0] + 2, ' ') << r.outputs << "\n";
  }
}

}  // namespace walker::apps
