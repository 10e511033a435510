#include <walker/verification/simulation/run_spec.hpp>

#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace walker::verify {

host::Mode effectiveMode(const RunSpec& spec) {
  return spec.tier == Tier::realistic ? host::Mode::sampled : spec.mode;
}

double controlPeriod(const RunSpec& spec) {
  return effectiveMode(spec) == host::Mode::sampled ? 1 / spec.rate_hz : 0;
}

sim::IntegratorKind effectiveIntegrator(const RunSpec& spec) {
  if (spec.integrator) return *spec.integrator;
  return effectiveMode(spec) == host::Mode::sampled ? sim::IntegratorKind::rk_merson
                                                    : sim::IntegratorKind::cpodes;
}

RunSetup runSetup(const RunSpec& spec, int joint_count) {
  RunSetup r;
  host::HostOptions& ho = r.host;
  ho.law.id = spec.law;
  ho.law.gains = spec.gains ? *spec.gains : control::Gains::defaults(joint_count);
  ho.law.law36 = spec.law36;
  ho.law.pss.form = spec.pss;
  ho.law.pss.eps = spec.eps;
  ho.law.pss.budget = spec.pss_budget;
  ho.reference = spec.reference;
  ho.mode = effectiveMode(spec);
  ho.rate_hz = spec.rate_hz;
  ho.torque_limits = spec.torque_limits;
  if (spec.tier == Tier::realistic) {
    // Sampled (above), torque and speed limits, 12-bit encoders with differentiated
    // rates, an estimated or pressure-pad GAF (docs/theory.md section 5, tiers).
    ho.torque_limits = true;
    ho.torque_scale = spec.torque_scale;
    ho.sensing = true;
    ho.sensors = spec.sensors;
    ho.sensors.gaf = spec.gaf;
  }
  r.mechanics = spec.mechanics;
  sim::SimOptions& so = r.sim;
  so.duration = spec.duration;
  so.output_interval = spec.output_interval;
  so.accuracy = spec.accuracy;
  so.integrator = effectiveIntegrator(spec);
  so.substeps = spec.substeps;
  so.fixed_step = spec.fixed_step;
  so.max_steps = spec.max_steps;
  so.max_wall_seconds = spec.max_wall_seconds;
  return r;
}

void applyFast(RunSpec& spec) {
  spec.mode = host::Mode::sampled;
  spec.rate_hz = kFast.rate_hz;
  spec.integrator = kFast.integrator;
  spec.accuracy = kFast.accuracy;
  spec.substeps = kFast.substeps;
  spec.fixed_step = kFast.fixed_step;
}

std::string fastText() {
  std::ostringstream os;
  os << "sampled at " << kFast.rate_hz << " Hz, " << sim::toString(kFast.integrator);
  if (kFast.integrator == sim::IntegratorKind::rk_merson_fixed)
    os << " with " << kFast.substeps << " steps per sample";
  else if (sim::takesFixedStep(kFast.integrator))
    os << " at a fixed " << std::setprecision(3) << 1e3 * kFast.fixed_step << " ms step";
  else
    os << " at accuracy " << std::scientific << std::setprecision(0) << kFast.accuracy;
  return os.str();
}

}  // namespace walker::verify
