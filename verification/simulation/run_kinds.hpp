// The kinds a run is made of that the pure records (TrialRow, the report) name: the
// integrator and the tier, each with its one table of names.  No Simbody.
#pragma once

#include <string>

#include <walker/core/enum_names.hpp>

namespace walker::sim {

/// cpodes, rk_merson, rk3: error-controlled at SimOptions::accuracy.  semi_explicit_euler2:
/// fixed step SimOptions::fixed_step (each step checked by two half steps).
/// semi_explicit_euler: Simbody's first-order semi-explicit (symplectic, gaming-style) Euler
/// at the fixed step SimOptions::fixed_step, one evaluation per step and no error estimate:
/// the loose end of the work-precision study, as MuJoCo's default Euler is.  rk_merson_fixed (sampled mode only): RK-Merson with
/// the fixed step h = 1 / (rate · substeps), synchronised with the samples, every hold
/// interval integrated a second time from the same start with steps 2h; the difference is
/// the run's own estimate of its integration error (Sample::step_error), which the energy
/// checks report against without gating (docs/theory.md section 5.3): an estimate, not a
/// bound (it can fall short at touchdowns).  The suites refuse it.
enum class IntegratorKind {
  cpodes, rk_merson, rk3, semi_explicit_euler2, rk_merson_fixed, semi_explicit_euler
};
// Their names as the command line, suite files and trial rows spell them: the one table.
constexpr EnumNames<IntegratorKind, 6> enumNames(IntegratorKind) {
  return {"integrator",
          {{{IntegratorKind::cpodes, "cpodes"},
            {IntegratorKind::rk_merson, "rk-merson"},
            {IntegratorKind::rk3, "rk3"},
            {IntegratorKind::semi_explicit_euler2, "semi-explicit-euler2"},
            {IntegratorKind::rk_merson_fixed, "rk-merson-fixed"},
            {IntegratorKind::semi_explicit_euler, "semi-explicit-euler"}}}};
}
inline const char* toString(IntegratorKind k) { return enumToString(k); }
/// Controls its error at SimOptions::accuracy: cpodes, rk-merson, rk3 (a suite's checks gate
/// only on these).
constexpr bool isErrorControlled(IntegratorKind k) {
  return k == IntegratorKind::cpodes || k == IntegratorKind::rk_merson || k == IntegratorKind::rk3;
}
/// Steps at SimOptions::fixed_step: semi-explicit-euler and semi-explicit-euler2.
constexpr bool takesFixedStep(IntegratorKind k) {
  return k == IntegratorKind::semi_explicit_euler || k == IntegratorKind::semi_explicit_euler2;
}
/// "cpodes", "rk-merson", "rk3", "semi-explicit-euler2", "rk-merson-fixed",
/// "semi-explicit-euler";
/// std::invalid_argument otherwise ("integrator 'x': expected ...").
inline IntegratorKind parseIntegrator(const std::string& s) { return enumParse<IntegratorKind>(s); }

}  // namespace walker::sim

namespace walker::verify {

/// ideal: exact measurement, no actuator limits unless asked for; realistic: sampled,
/// torque and speed limits, the sensor and GAF models (docs/theory.md section 5, tiers).
enum class Tier { ideal, realistic };
constexpr EnumNames<Tier, 2> enumNames(Tier) {
  return {"tier", {{{Tier::ideal, "ideal"}, {Tier::realistic, "realistic"}}}};
}

inline const char* toString(Tier t) { return enumToString(t); }
/// "ideal" or "realistic"; std::invalid_argument otherwise ("tier 'x': expected ...").
inline Tier parseTier(const std::string& s) { return enumParse<Tier>(s); }

}  // namespace walker::verify
