// Output samples of any hosted legged system: the Sample (verification/simulation/sample.hpp)
// of a State, with the torque replay and the dense measurement that the checks compare the
// host's with (verification/oracle/reference.hpp).  verification/simulation/simulation.cpp
// records the walker's runs with it; a program that builds and integrates a System of its own
// records its States with it and gives the samples to verify::runChecks.
//
// The replay: every law is recomputed by its reference in the law table
// (controller/law_table.hpp): a built-in law's file writes it from the equation, apart from
// its evaluation; a registered law brings its own at registration, and one without is not
// replayed (Sample::replayed false, and the replay check says why).
#pragma once

#include <Simbody.h>

#include <Eigen/Core>

#include <string>
#include <vector>

#include <walker/controller/law_table.hpp>
#include <walker/controller/simbody/host.hpp>
#include <walker/verification/oracle/reference.hpp>
#include <walker/verification/simulation/plausibility.hpp>
#include <walker/verification/simulation/sample.hpp>

namespace walker::sim {

/// The robot's plausibility limits (verify::PlausibilityLimits, check 13): its ground, the
/// base's height in `standing` (a State of its System realized to Position at least), its
/// bodies', joints' and feet's names (bodies: the base, then the body each joint moves, as
/// Sample::body_pose), its joint limits and foot radii, and the default bounds.
verify::PlausibilityLimits plausibilityLimits(const host::ControllerHost& host,
                                              const SimTK::State& standing,
                                              std::vector<std::string> body_names);

class Recorder {
 public:
  /// Records the States of `host`'s system (it must outlive the recorder).  `replay`:
  /// recompute the law's torque and the dense measurement at every sample.
  explicit Recorder(const host::ControllerHost& host, bool replay = true);

  /// The sample at a State of the host's system (realized to Acceleration inside).  Not
  /// thread-safe (its scratch is its own): one Recorder per thread.
  Sample record(const SimTK::State& s) const;

  /// The energy terms the balances are made of (KE, PE_gravity, ½eᵀK_P e, the ledger) at a
  /// State realized to Acceleration: what record() puts in those fields, without the rest.
  Sample::EnergyTerms energyTerms(const SimTK::State& s) const;

 private:
  void replay(const SimTK::State& s, Sample& out) const;

  const host::ControllerHost& host_;
  bool replay_;
  mutable verify::DenseScratch dense_;
  mutable control::Measurement dense_m_;
  mutable control::Measurement seen_m_;  ///< rigid feet, sampled: what the law read, densely
  Eigen::VectorXd torque_limit_, speed_limit_;
  const control::LawEntry* law_;  ///< the run's law: its outputs, its reference
};

}  // namespace walker::sim
