// The trajectory CSV of `walker simulate --out` (README.md, "CSV columns"): one table of its
// columns, in file order, each with its name, unit and meaning and how its value comes
// from a Sample.  The writer (sim::CsvWriter) writes the header and every row from this
// table; the readers (apps/plot.cpp, apps/animate.cpp, the tests) name their columns
// through it, so that a column renamed here is renamed for all of them.  The file's format
// is the users' (their scripts read it): a change here is a change of README.md's table,
// which tests/test_csv_schema.cpp holds to it.  Plain data, no Simbody.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <walker/core/ledger.hpp>
#include <walker/verification/simulation/sample.hpp>

namespace walker::sim::csv {

/// Whose column: one per run, or one per joint, foot, body, further ledger term or output
/// of the run's law, named by putting that one's name for the `<>` of the column's name.
enum class Per { run, joint, foot, body, ledger, law };

struct Column {
  /// "t", "q_<>", "F_<>_x": `<>` is the joint's, the foot's (its leg's), the body's, the
  /// ledger term's or the law output's name.
  const char* pattern;
  Per per;
  /// Columns of one group are written entity by entity (F_FL_x, F_FL_y, F_FL_z, F_FR_x,
  /// ...); groups in table order.
  int group;
  const char* unit;     ///< "s", "rad", "N m", "J", "1" for a count or a flag
  const char* meaning;
  /// Its value in sample s; k: the joint, foot, body, ledger term or law output's index.
  double (*value)(const Sample& s, std::size_t k);
  /// Written minus its value in the first row (energy_residual).
  bool from_first_row = false;

  /// The column's name for `who` (a joint, leg, body, ledger term or law output; ignored
  /// per run).
  std::string name(const std::string& who = "") const;
  /// `who` if `column` is this column's name for some who ("q_RR_knee" of "q_<>":
  /// "RR_knee"), nothing otherwise.
  std::optional<std::string> match(const std::string& column) const;
};

// The columns, by what they hold.  Per joint (paper order):
extern const Column q, qd, tau, qdes, qddes, taupss;
// per foot: the contact force of the ground on it, in Ground [N]
extern const Column F_x, F_y, F_z;
// per run:
extern const Column t;
extern const Column com_x, com_y, com_z, com_vx, com_vy, com_vz;
extern const Column trunk_x, trunk_y, trunk_z, trunk_roll, trunk_pitch, trunk_yaw;
extern const Column trunk_vx, trunk_vy, trunk_vz, trunk_wx, trunk_wy, trunk_wz;
extern const Column kinetic_energy, potential_gravity, potential_contact, dissipated_contact;
extern const Column actuator_work, contact_work, energy_residual;
/// The rest of the energy ledger, one column per term (host::kLedgerTerms but W_act and
/// W_c, written as actuator_work and contact_work), named by the term.
extern const Column ledger;
/// The outputs of the run's law (control::LawEntry::outputs, in its order), each named by
/// the law: (36)'s kappa, f_v and p_s; none for a law that declares none.
extern const Column law_output;
extern const Column sigma, pss_power, pss_active, spring_energy, feet_in_contact;
extern const Column seen_com_vx, seen_com_vy, seen_com_vz;
/// per foot: the vertical force the law saw
extern const Column seen_F_z;
/// per body: its origin in Ground and its orientation quaternion (w first)
extern const Column pose_x, pose_y, pose_z, pose_qw, pose_qx, pose_qy, pose_qz;

/// Every column, in file order.
extern const std::array<const Column*, 53> kColumns;

/// The ledger terms that have a `ledger` column of their own: host::kLedgerTerms' indices
/// but W_act's and W_c's, in the table's order.
const std::vector<std::size_t>& ledgerColumnTerms();

/// The names a file's per-entity columns are made of.
struct Entities {
  std::vector<std::string> joints;  ///< paper order
  std::vector<std::string> feet;    ///< the legs' names, foot order
  std::vector<std::string> bodies;  ///< sim::bodyNames
  std::vector<std::string> law_outputs;  ///< the run's law's outputs' names, in its order
};

/// One column of a file: the schema's column and whose it is.
struct FileColumn {
  const Column* column;
  std::size_t k;  ///< the joint, foot, body, ledger term or law output's index
  std::string name;
};

/// The file's columns, in order: the header line is their names joined by commas.  Throws
/// std::invalid_argument, naming it, for a column name that two columns would share (a
/// law's output named like another column).
std::vector<FileColumn> fileColumns(const Entities& e);

}  // namespace walker::sim::csv
