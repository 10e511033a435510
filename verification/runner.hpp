// The verification runner: plans a suite's jobs, runs them on a thread pool (one System
// per trial, so one per thread at a time), checks each trial and writes one JSON row per
// trial.  Results do not depend on the thread count or on sharding: every trial is
// seeded from the master seed and its index alone, and rows are written in job order.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/morphology.hpp"
#include "verification/suite.hpp"

namespace walker::verify {

/// A random initial state drawn from a family (SPEC.md section 5).
struct InitialState {
  std::vector<double> q;        ///< joint angles, paper order [rad]
  std::vector<double> qdot;     ///< joint rates [rad/s]
  double rpy[3] = {0, 0, 0};    ///< base roll, pitch, yaw [rad]
  double w[3] = {0, 0, 0};      ///< base angular velocity in G [rad/s]
  double v[3] = {0, 0, 0};      ///< base velocity in G [m/s]
  double lift = 0;              ///< lowest foot above touching [m]
};

/// Draws the initial state of a trial (the generator is advanced by exactly the draws).
InitialState drawInitialState(const Family& f, const model::Morphology& m, SplitMix64& rng);

/// Runs one job to its row (never throws for a failing trial: that is an error row).
nlohmann::json runJob(const Suite& suite, const model::Morphology& morph, const Job& job);

struct VerifyOptions {
  std::string suite = "ci";
  std::string morphology;                 ///< a preset or model file (empty: the suite's)
  std::vector<control::LawId> laws;       ///< restrict to these (empty: the suite's)
  int trials = -1;                        ///< override every family's trial count
  bool convergence = true;                ///< run the suite's convergence studies
  std::optional<std::uint64_t> seed;      ///< override the master seed
  int threads = 0;                        ///< 0: the number of cores
  int shard = 0, shards = 1;              ///< run jobs k with k mod shards == shard
  std::string out_dir = "verify-out";
  bool progress = false;                  ///< progress line on stderr
};

/// The suite as the options change it (laws, trials, seed).
Suite effectiveSuite(const VerifyOptions& opt);

/// Runs the suite; writes OUT/trials.jsonl (job order), OUT/summary.json, OUT/report.md;
/// prints the summary table to `out`.  Returns the exit status: 0 when every gating check
/// passed, 1 otherwise.  Throws std::invalid_argument for bad options.
int runVerify(const VerifyOptions& opt, std::ostream& out);

}  // namespace walker::verify
