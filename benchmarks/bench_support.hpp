// Shared set-up for walker-bench and walker-profile: warm hosted walkers (inputs prepared
// before any timing), the naive dense measurement the O(n) host is compared with, the
// start states and references of the throughput cases, and the closure residual of a
// trajectory.  Nothing here is timed.
#pragma once

#include <Simbody.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <walker/controller/laws.hpp>
#include <walker/controller/measurement.hpp>
#include <walker/controller/reference.hpp>
#include <walker/controller/simbody/host.hpp>
#include <walker/model/morphology.hpp>
#include <walker/model/simbody/walker_model.hpp>
#include <walker/verification/oracle/reference.hpp>
#include <walker/verification/simulation/simulation.hpp>

namespace walker::bench {

/// The base morphology of every benchmark (the default walker) and its generated
/// variants: legs = 4 is the preset itself (withLegCount(preset, 4) reproduces it).
model::Morphology morphologyWithLegs(int legs);

/// Law parameters as the benchmarks use them: default gains, regularized PSS (ε = 1e-2);
/// eq36 gets the servo's 1.5 N·m budget (it requires one).
control::LawParams lawParams(control::LawId id, int n);

/// q_d = posture + 0.05 sin(2π f_k t + φ_k), f_k from 0.5 to 1.5 Hz over the joints,
/// φ_k = 2π k / n: a tracking load for (27) with every joint moving (the crawl itself is
/// the `sim/eq36/realistic-walk` case).
std::shared_ptr<const control::Reference> sinusoids(const model::Morphology& m);

/// A stance start: the posture with joint angles within ±dq, joint rates within ±dqdot,
/// the feet pressed in by the static penetration: verify::perturbedJoints from a SplitMix64
/// of `seed`, as `walker simulate --perturb dq --seed seed` draws it (with dqdot = 10 dq).
void perturbStance(const model::WalkerModel& wm, SimTK::State& s, std::uint64_t seed,
                   double dq, double dqdot);

/// A hosted walker warmed to a realistic state: a perturbed stance start (±0.05 rad,
/// ±0.5 rad/s) integrated 0.2 s under law eq22 (continuous, regularized PSS, CPodes
/// 1e-6).  `warm` is realized to Acceleration.  `bare` is the same morphology without
/// the host (gravity + contacts only) and `warm_bare` its State with the same q, u, t.
struct Walker {
  int legs = 0;
  int n = 0;
  model::Morphology morph;
  std::unique_ptr<model::WalkerModel> model;
  std::unique_ptr<host::ControllerHost> host;
  std::unique_ptr<model::WalkerModel> bare;
  SimTK::State warm, warm_bare;
  int feet_in_contact = 0;
};
/// A copy of a snapshot State, its cache invalidated from Instance up and realized to
/// Acceleration again (a copied State's lazily computed cache entries may otherwise be
/// stale with respect to their prerequisites).
SimTK::State restore(const SimTK::System& sys, const SimTK::State& snapshot);

/// Built on first use and kept (one per leg count; single-threaded use only).
const Walker& walker(int legs);

/// The naive measurement the host is compared with: the verification's dense one
/// (verification/oracle/reference.hpp: calcM, dense station and CoM Jacobians).
using NaiveScratch = verify::DenseScratch;
inline void naiveMeasurement(const host::LeggedSystem& sys, const control::Reference* reference,
                             const SimTK::State& s, control::Measurement& m, NaiveScratch& w) {
  verify::denseMeasurement(sys, reference, s, m, w);
}

/// Largest absolute difference over the model-based fields (G, h, J_cᵀf_g, f_g, v_c,
/// foot points and velocities), for checking the naive measurement against the host's.
double maxDifference(const control::Measurement& a, const control::Measurement& b);

/// The law's closure residual between two samples (docs/theory.md section 4, closure table,
/// read from lawInfo(id).claim): ΔQ + D_j + [A_f] + [A_j] + [A_c] - supply - [W_rot] - Π
/// - [U].  NaN for a law without a claim (pd).
double closureResidual(control::LawId id, const sim::Sample& s0, const sim::Sample& s);

/// "model name" of the first CPU in /proc/cpuinfo ("unknown" if unreadable).
std::string cpuModel();

}  // namespace walker::bench
