// A run's plan: every job of the suite as the options made it (its identity: study, law,
// configuration, family, trial, seed), the options that produced it, and its digest.  The
// runner writes it to OUT/plan.json before the first job runs; merge and --resume read it
// and check every row against it, so that rows of another plan (other --laws, another
// --morphology, another shard) are refused naming the first mismatch.
//
// OUT/plan.json:
//   {"plan": DIGEST, "suite": NAME, "master_seed": "S", "morphology": NAME,
//    "morphology_digest": HEX, "shard": i, "shards": K,
//    "options": {"suite", "laws", "morphology", "trials", "seed", "convergence",
//                "controller"} as given,
//    "jobs": [{"job", "study", <the row's configuration>, "trial", "seed"}, ...]}
// The digest is FNV-1a 64 (trial_row.hpp checksum) of the suite's name, master seed, the
// morphology's digest and every job's entry.  It leaves out the version (merge has its own
// rule for versions), the shard (the shards of one run share the plan) and how the options
// were spelled (two spellings of one job list are one plan).  Every row carries the digest
// ("plan") under its checksum.  Both are integrity checks against corruption and mix-ups,
// not signatures: anyone can recompute them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <walker/verification/suite/trial_row.hpp>

namespace walker::verify {

struct Plan {
  std::string suite;  ///< the suite's name
  std::uint64_t master_seed = 0;
  std::string morphology;         ///< the robot's name
  std::string morphology_digest;  ///< checksum of its model file's canonical JSON
  int shard = 0, shards = 1;      ///< the shard that ran (--shard i/K)
  /// The options as given (walker verify's spelling), for messages.
  nlohmann::ordered_json options = nlohmann::ordered_json::object();
  std::vector<nlohmann::ordered_json> jobs;  ///< planEntry of each job, in job order
  std::string digest;                        ///< computeDigest(), as written
  std::string where;                         ///< the file it was read from

  /// The digest of the plan's content (see above).
  std::string computeDigest() const;
};

/// The part of a row the plan fixes: job, study, rowConfiguration, trial, seed.
nlohmann::ordered_json planEntry(const TrialRow& row);

/// "" if the row belongs to the plan (its job is in the plan and in its shard, its entry
/// is the plan's, its "plan" is the plan's digest), else the first mismatch, e.g. "law
/// eq22, but the plan's job 3 is law eq25".
std::string planMismatch(const TrialRow& row, const Plan& plan);

/// The first of the options by which two plans differ, as "--laws eq22 here, eq25 in
/// OTHER", or "" when their options agree.
std::string planDifference(const Plan& here, const Plan& other);

/// The option name a difference of planDifference starts with ("--laws"), or "".
std::string differingOption(const Plan& here, const Plan& other);

/// OUT/plan.json's text.
std::string planJson(const Plan& plan);

/// Writes `plan` to `file` through io::AtomicFile.  Throws io::WriteError.
void writePlan(const Plan& plan, const std::filesystem::path& file);

/// Reads a plan.json (a regular file of at most kMaxRunFileBytes).  Throws RowError naming
/// the file and the key, or the digest that does not match the content.
Plan readPlan(const std::filesystem::path& file);

/// Refuses (RowError) two rows of one job, naming the job and both rows' "FILE:LINE".
void refuseDuplicateRows(const std::vector<TrialRow>& rows);

}  // namespace walker::verify
