// Running a hosted walker: one System (model + controller host) per Simulation, an
// integrator, and a trajectory of output samples carrying the state, the torques, the
// contact forces and the energy ledger.  One Simulation per thread.
#pragma once

#include <functional>
#include <iosfwd>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "controller/simbody/host.hpp"
#include "model/walker_model.hpp"

namespace walker::sim {

enum class IntegratorKind { cpodes, rk_merson, rk3, semi_explicit_euler2 };
const char* toString(IntegratorKind k);
/// "cpodes", "rk-merson", "rk3", "semi-explicit-euler2"
IntegratorKind parseIntegrator(const std::string& s);

struct SimOptions {
  double duration = 2.0;          ///< [s]
  double output_interval = 0.01;  ///< output sample spacing [s]
  double accuracy = 1e-6;         ///< integrator relative accuracy
  IntegratorKind integrator = IntegratorKind::cpodes;
  double fixed_step = 2.5e-4;     ///< step of the fixed-step integrator [s]
  double max_wall_seconds = std::numeric_limits<double>::infinity();
  long max_steps = std::numeric_limits<long>::max();
};

/// One output sample: everything a check or a CSV row needs, at time t.
struct Sample {
  double t = 0;
  std::vector<double> q, qdot, tau;             ///< joints, paper order
  std::vector<double> foot_force;               ///< 3 per foot, force on the robot [N]
  double com[3] = {0, 0, 0}, com_vel[3] = {0, 0, 0};
  double trunk_pos[3] = {0, 0, 0}, trunk_rpy[3] = {0, 0, 0};
  double trunk_vel[3] = {0, 0, 0}, trunk_omega[3] = {0, 0, 0};
  double kinetic_energy = 0, potential_gravity = 0, potential_contact = 0;
  double dissipated_contact = 0;
  host::Ledger ledger;
  double kappa = 1;
  double sigma = 0, pss_power = 0, f_v = 0, p_s = 0;
  double spring_energy = 0;  ///< ½eᵀK_P e with the current K_P
  double max_abs_tau_pss = 0;
  bool pss_active = false;
  int feet_in_contact = 0;

  /// Physics balance E = KE + PE_gravity - W_act - W_c (constant in exact arithmetic).
  double physicsEnergy() const {
    return kinetic_energy + potential_gravity - ledger.W_act - ledger.W_c;
  }
  /// Storage Q = KE + ½eᵀK_P e.
  double storage() const { return kinetic_energy + spring_energy; }
};

struct RunResult {
  bool finished = false;        ///< reached the duration
  std::string stop_reason;      ///< why not, when not finished
  double t_end = 0;
  double wall_seconds = 0;
  long steps = 0;
  double realTimeFactor() const { return wall_seconds > 0 ? t_end / wall_seconds : 0; }
};

class Simulation {
 public:
  Simulation(const model::Morphology& morphology, host::HostOptions host_options,
             SimOptions sim_options);
  ~Simulation();

  model::WalkerModel& model() { return *model_; }
  const host::ControllerHost& host() const { return *host_; }
  const SimOptions& options() const { return opts_; }

  /// The initial State (standing, by default); change it before run().
  SimTK::State& initialState() { return initial_; }

  /// Integrates from the initial State to the duration, calling `on_sample` at t = 0
  /// and every output interval.  Never throws for integrator failures, non-finite
  /// states or exceeded budgets: those end the run with a stop reason.
  RunResult run(const std::function<void(const Sample&)>& on_sample);

  /// The sample at a State (realized to Acceleration inside).
  Sample sampleAt(const SimTK::State& s) const;

 private:
  std::unique_ptr<model::WalkerModel> model_;
  std::unique_ptr<host::ControllerHost> host_;
  SimOptions opts_;
  SimTK::State initial_;
};

/// Writes samples as CSV (columns documented in README.md).
class CsvWriter {
 public:
  CsvWriter(std::ostream& out, const model::WalkerModel& model);
  /// Writes one row; energy_residual is relative to the first row written.
  void write(const Sample& s);

 private:
  std::ostream& out_;
  bool started_ = false;
  double e0_ = 0;
};

}  // namespace walker::sim
