#include <walker/verification/simulation/csv_schema.hpp>

#include <set>
#include <stdexcept>

namespace walker::sim::csv {

namespace {

constexpr const char* kHole = "<>";

}  // namespace

std::string Column::name(const std::string& who) const {
  std::string s = pattern;
  const auto at = s.find(kHole);
  if (at != std::string::npos) s.replace(at, 2, who);
  return s;
}

std::optional<std::string> Column::match(const std::string& column) const {
  const std::string p = pattern;
  const auto at = p.find(kHole);
  if (at == std::string::npos) return column == p ? std::optional<std::string>("") : std::nullopt;
  const std::string head = p.substr(0, at), tail = p.substr(at + 2);
  if (column.size() <= head.size() + tail.size() || column.compare(0, head.size(), head) != 0 ||
      column.compare(column.size() - tail.size(), tail.size(), tail) != 0)
    return std::nullopt;
  return column.substr(head.size(), column.size() - head.size() - tail.size());
}

// Groups: 0 t; 1-6 the per-joint columns, each its own; 7 the feet's forces; 8 the
// run's; 9 the ledger; 10 the law's outputs; 11 the run's; 12 the feet's seen forces; 13
// the bodies' poses.
#define WALKER_RUN(c, unit, meaning, expr) \
  const Column c{#c, Per::run, 8, unit, meaning, [](const Sample& s, std::size_t) { return double(expr); }};

const Column t{"t", Per::run, 0, "s", "time", [](const Sample& s, std::size_t) { return s.t; }};

const Column q{"q_<>", Per::joint, 1, "rad", "joint angle",
               [](const Sample& s, std::size_t k) { return s.q.at(k); }};
const Column qd{"qd_<>", Per::joint, 2, "rad/s", "joint rate",
                [](const Sample& s, std::size_t k) { return s.qdot.at(k); }};
const Column tau{"tau_<>", Per::joint, 3, "N m", "applied joint torque",
                 [](const Sample& s, std::size_t k) { return s.tau.at(k); }};
const Column qdes{"qdes_<>", Per::joint, 4, "rad", "desired angle q_d",
                  [](const Sample& s, std::size_t k) { return s.q_des.at(k); }};
const Column qddes{"qddes_<>", Per::joint, 5, "rad/s", "desired rate q̇_d",
                   [](const Sample& s, std::size_t k) { return s.qdot_des.at(k); }};
const Column taupss{"taupss_<>", Per::joint, 6, "N m", "the PSS torque v σ",
                    [](const Sample& s, std::size_t k) { return s.tau_pss.at(k); }};

const Column F_x{"F_<>_x", Per::foot, 7, "N", "contact force of the ground on the foot, x",
                 [](const Sample& s, std::size_t k) { return s.foot_force.at(3 * k); }};
const Column F_y{"F_<>_y", Per::foot, 7, "N", "contact force of the ground on the foot, y",
                 [](const Sample& s, std::size_t k) { return s.foot_force.at(3 * k + 1); }};
const Column F_z{"F_<>_z", Per::foot, 7, "N", "contact force of the ground on the foot, z",
                 [](const Sample& s, std::size_t k) { return s.foot_force.at(3 * k + 2); }};

WALKER_RUN(com_x, "m", "centre of mass position in Ground", s.com[0])
WALKER_RUN(com_y, "m", "centre of mass position in Ground", s.com[1])
WALKER_RUN(com_z, "m", "centre of mass position in Ground", s.com[2])
WALKER_RUN(com_vx, "m/s", "centre of mass velocity in Ground", s.com_vel[0])
WALKER_RUN(com_vy, "m/s", "centre of mass velocity in Ground", s.com_vel[1])
WALKER_RUN(com_vz, "m/s", "centre of mass velocity in Ground", s.com_vel[2])
WALKER_RUN(trunk_x, "m", "origin of the base (the middle trunk segment) in Ground", s.trunk_pos[0])
WALKER_RUN(trunk_y, "m", "origin of the base (the middle trunk segment) in Ground", s.trunk_pos[1])
WALKER_RUN(trunk_z, "m", "origin of the base (the middle trunk segment) in Ground", s.trunk_pos[2])
WALKER_RUN(trunk_roll, "rad", "the base's orientation, R = Rz(yaw) Ry(pitch) Rx(roll)", s.trunk_rpy[0])
WALKER_RUN(trunk_pitch, "rad", "the base's orientation, R = Rz(yaw) Ry(pitch) Rx(roll)", s.trunk_rpy[1])
WALKER_RUN(trunk_yaw, "rad", "the base's orientation, R = Rz(yaw) Ry(pitch) Rx(roll)", s.trunk_rpy[2])
WALKER_RUN(trunk_vx, "m/s", "the base origin's velocity in Ground", s.trunk_vel[0])
WALKER_RUN(trunk_vy, "m/s", "the base origin's velocity in Ground", s.trunk_vel[1])
WALKER_RUN(trunk_vz, "m/s", "the base origin's velocity in Ground", s.trunk_vel[2])
WALKER_RUN(trunk_wx, "rad/s", "the base's angular velocity in Ground", s.trunk_omega[0])
WALKER_RUN(trunk_wy, "rad/s", "the base's angular velocity in Ground", s.trunk_omega[1])
WALKER_RUN(trunk_wz, "rad/s", "the base's angular velocity in Ground", s.trunk_omega[2])
WALKER_RUN(kinetic_energy, "J", "KE", s.kinetic_energy)
WALKER_RUN(potential_gravity, "J", "m g z_c", s.potential_gravity)
WALKER_RUN(potential_contact, "J", "Hertz energy stored in the contacts", s.potential_contact)
WALKER_RUN(dissipated_contact, "J", "energy the contacts have dissipated, integrated in the State",
           s.dissipated_contact)
WALKER_RUN(actuator_work, "J", "W_act = ∫ q̇ᵀτ, integrated in the State", s.ledger.W_act)
WALKER_RUN(contact_work, "J", "W_c = ∫ Σ F_i·v_i, integrated in the State", s.ledger.W_c)
const Column energy_residual{
    "energy_residual", Per::run, 8, "J",
    "(KE + PE_g - W_act - W_c - W_stop) minus its initial value: zero up to integration error",
    [](const Sample& s, std::size_t) { return s.physicsEnergy(); }, true};

const Column ledger{"<>", Per::ledger, 9, "J", "the rest of the energy ledger (host::kLedgerTerms)",
                    [](const Sample& s, std::size_t k) {
                      return s.ledger.*host::kLedgerTerms.at(k).member;
                    }};

const Column law_output{"<>", Per::law, 10, "as the law declares",
                       "the outputs of the run's law (control::LawOutput), named by it",
                       [](const Sample& s, std::size_t k) { return s.law_outputs.at(k); }};

#undef WALKER_RUN
#define WALKER_RUN(c, unit, meaning, expr) \
  const Column c{#c, Per::run, 11, unit, meaning, [](const Sample& s, std::size_t) { return double(expr); }};
WALKER_RUN(sigma, "W", "the PSS's σ", s.sigma)
WALKER_RUN(pss_power, "W", "the PSS torque's power", s.pss_power)
WALKER_RUN(pss_active, "1", "1 while the PSS is active, else 0", s.pss_active ? 1 : 0)
WALKER_RUN(spring_energy, "J", "½eᵀK_P e with the current K_P", s.spring_energy)
WALKER_RUN(feet_in_contact, "1", "the number of feet touching the ground", s.feet_in_contact)
WALKER_RUN(seen_com_vx, "m/s", "the CoM velocity the law saw at the last control sample", s.seen_com_vel[0])
WALKER_RUN(seen_com_vy, "m/s", "the CoM velocity the law saw at the last control sample", s.seen_com_vel[1])
WALKER_RUN(seen_com_vz, "m/s", "the CoM velocity the law saw at the last control sample", s.seen_com_vel[2])
#undef WALKER_RUN

const Column seen_F_z{"seen_F_<>_z", Per::foot, 12, "N", "the vertical foot force the law saw at the last sample",
                      [](const Sample& s, std::size_t k) { return s.seen_foot_fz.at(k); }};

#define WALKER_POSE(c, axis, i, unit, meaning)                  \
  const Column c{"pose_<>_" axis, Per::body, 13, unit, meaning, \
                 [](const Sample& s, std::size_t k) { return s.body_pose.at(7 * k + i); }};
WALKER_POSE(pose_x, "x", 0, "m", "origin of the body in Ground")
WALKER_POSE(pose_y, "y", 1, "m", "origin of the body in Ground")
WALKER_POSE(pose_z, "z", 2, "m", "origin of the body in Ground")
WALKER_POSE(pose_qw, "qw", 3, "1", "the body's orientation in Ground, a unit quaternion")
WALKER_POSE(pose_qx, "qx", 4, "1", "the body's orientation in Ground, a unit quaternion")
WALKER_POSE(pose_qy, "qy", 5, "1", "the body's orientation in Ground, a unit quaternion")
WALKER_POSE(pose_qz, "qz", 6, "1", "the body's orientation in Ground, a unit quaternion")
#undef WALKER_POSE

const std::array<const Column*, 53> kColumns = {{
    &t, &q, &qd, &tau, &qdes, &qddes, &taupss, &F_x, &F_y, &F_z,
    &com_x, &com_y, &com_z, &com_vx, &com_vy, &com_vz,
    &trunk_x, &trunk_y, &trunk_z, &trunk_roll, &trunk_pitch, &trunk_yaw,
    &trunk_vx, &trunk_vy, &trunk_vz, &trunk_wx, &trunk_wy, &trunk_wz,
    &kinetic_energy, &potential_gravity, &potential_contact, &dissipated_contact,
    &actuator_work, &contact_work, &energy_residual, &ledger, &law_output,
    &sigma, &pss_power, &pss_active, &spring_energy, &feet_in_contact,
    &seen_com_vx, &seen_com_vy, &seen_com_vz, &seen_F_z,
    &pose_x, &pose_y, &pose_z, &pose_qw, &pose_qx, &pose_qy, &pose_qz,
}};

const std::vector<std::size_t>& ledgerColumnTerms() {
  static const std::vector<std::size_t> terms = [] {
    std::vector<std::size_t> v;
    for (std::size_t i = 0; i < host::kLedgerTerms.size(); ++i)
      if (host::kLedgerTerms[i].member != &host::Ledger::W_act &&
          host::kLedgerTerms[i].member != &host::Ledger::W_c)
        v.push_back(i);
    return v;
  }();
  return terms;
}

std::vector<FileColumn> fileColumns(const Entities& e) {
  std::vector<FileColumn> out;
  for (std::size_t i = 0; i < kColumns.size();) {
    std::size_t end = i;  // the group [i, end)
    while (end < kColumns.size() && kColumns[end]->group == kColumns[i]->group) ++end;
    const Per per = kColumns[i]->per;
    std::vector<std::pair<std::size_t, std::string>> who;  // whose columns: index, name
    if (per == Per::run) {
      who.push_back({0, ""});
    } else if (per == Per::ledger) {
      for (std::size_t k : ledgerColumnTerms()) who.push_back({k, host::kLedgerTerms[k].name});
    } else if (per == Per::law) {
      for (std::size_t k = 0; k < e.law_outputs.size(); ++k) who.push_back({k, e.law_outputs[k]});
    } else {
      const std::vector<std::string>& names =
          per == Per::joint ? e.joints : per == Per::foot ? e.feet : e.bodies;
      for (std::size_t k = 0; k < names.size(); ++k) who.push_back({k, names[k]});
    }
    for (const auto& [k, name] : who)
      for (std::size_t c = i; c < end; ++c) out.push_back({kColumns[c], k, kColumns[c]->name(name)});
    i = end;
  }
  // A law's output, a joint or a body named like another column would make the file
  // ambiguous to every reader.
  std::set<std::string> names;
  for (const FileColumn& c : out)
    if (!names.insert(c.name).second)
      throw std::invalid_argument("CSV column '" + c.name +
                                  "' twice: a law's output, a joint, a leg or a body is named "
                                  "so that its column has another column's name");
  return out;
}

}  // namespace walker::sim::csv
