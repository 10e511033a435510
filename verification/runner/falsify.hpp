// `walker falsify` (docs/theory.md section 5.7): the initial state in a suite family's box
// that minimises a claim's robustness (verification/checks/robustness.hpp), found by the search
// of verification/runner/falsify_search.hpp, each evaluation a full trial of the suite's runner
// with every gating check; beside it, at the same budget, the worst of seeded random
// sampling of the same box.  And the replay of a state it found (walker simulate
// --initial).
//
// The box of a family: each joint within ±joint_range of the posture (clamped to its
// limits), each joint rate within ±joint_rate, roll and pitch within ±tilt_deg, yaw in
// [-π, π], the base's angular velocity within ±base_rate and velocity within ±base_speed,
// the lift in [lift_min, lift_max]; coordinates of zero width are held.  A point is applied
// as the family's start applies a random draw: an equilibrium start offsets the law's
// equilibrium by (q - posture) and re-seats the base on its feet, so every start stays
// contact-consistent.
//
// OUT (--out):
//   worst.json          the search's worst start as a reproducible row: the falsify
//                       specification (suite text, law, claim, family or experiment), the
//                       State's q and u, the trial row (robustness, ledger, checks)
//   random-worst.json   the same for random sampling's worst
//   curve.csv           per evaluation: each method's robustness, gating, best so far
//   curve.dat, curve.gp, curve.png   the best-so-far curves (gnuplot; the PNG when found)
//   evaluations.jsonl   every evaluation: method, phase, point, robustness, gating, note
//   summary.json        the two worsts, first violations, gating failures, wall time
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>

#include <walker/model/morphology.hpp>
#include <walker/verification/suite/trial_row.hpp>

namespace walker::verify {

struct FalsifyOptions {
  std::string suite = "ci";       ///< a compiled-in suite or a suite file
  std::string law;                ///< required
  std::string claim = "literal";  ///< "literal" or "gas"
  std::string family;             ///< the family whose box is searched (or the experiment's)
  /// An experiment of the suite: its run configuration and its family (e.g. ci's
  /// damped-regulation: (27) at K_D = 0.5, continuous, q_d held).  Empty: the suite's run.
  std::string experiment;
  int budget = 200;  ///< simulations per method, >= 1
  int threads = 1;   ///< >= 1: with 2 or more, random sampling runs beside the search
  std::uint64_t seed = 1;
  std::string out_dir = "falsify-out";
  bool random = true;  ///< also run the random-sampling baseline
  std::string gnuplot = "gnuplot";
};

/// Runs both methods, writes OUT and prints the outcome.  Returns 0 (a finding either way;
/// 1 when no evaluation of the search passed gating).  Throws std::invalid_argument for bad
/// options (naming the option and its value): an unknown law or claim, a budget < 1, a
/// family or experiment the suite does not have or that does not run the law, a law
/// without the claim.
int runFalsify(const FalsifyOptions& opt, std::ostream& out);

struct Job;
struct Suite;

/// A suite's falsification search as a job (study "falsify", suite.hpp FalsifySearch):
/// both methods on this thread, and the row `planned` (plannedRow) filled with the
/// search's worst trial and the outcome of both (TrialRow::falsify).  Its gating passes
/// when some trial of the search passed gating.
TrialRow falsifyJobRow(const Suite& suite, const model::Morphology& morph, const Job& job,
                       TrialRow planned);

struct Replay {
  TrialRow row;         ///< the trial run again
  double recorded = 0;  ///< the row file's robustness of its claim
  double replayed = 0;
  std::string claim;
  bool reproduced = false;  ///< equal to the row's digits (as the row writes numbers)
};

/// Replays a row file written by runFalsify: the suite (refused if its text changed), law,
/// configuration and family it names, from its exact State.  With `csv_file` not empty
/// the trajectory is written there (walker simulate's CSV).  Throws std::invalid_argument
/// for a file that is not such a row file (naming the key).
Replay replayFalsified(const std::string& row_file, const std::string& csv_file = "");

}  // namespace walker::verify
