// Tests of the exploratory end of `walker simulate` (issue 22): accuracies up to 1e-2 are
// accepted and their energy checks report without gating; `--fast` applies its preset
// (benchmarks/README.md, "Work-precision"), refuses the options it sets, and its run
// stays plausible; ungateEnergyChecks leaves the other checks gating.
#include <boost/test/unit_test.hpp>

#include <unistd.h>

#include <filesystem>
#include <string>

#include <walker/verification/checks/checks.hpp>

#include "support/run_walker.hpp"

namespace fs = std::filesystem;
using walker::test::Run;

namespace {

const fs::path kDir = fs::temp_directory_path() / ("walker_test_fast_" + std::to_string(::getpid()));

struct Scratch {
  Scratch() {
    fs::remove_all(kDir);
    fs::create_directories(kDir);
  }
  ~Scratch() { fs::remove_all(kDir); }
};

Run runWalker(const std::vector<std::string>& args) { return walker::test::runWalkerIn(kDir, args, 60); }

}  // namespace

BOOST_FIXTURE_TEST_SUITE(fast, Scratch)

BOOST_AUTO_TEST_CASE(exploratory_accuracy_is_accepted_and_does_not_gate) {
  const Run r = runWalker({"simulate", "--law", "eq22", "--mode", "sampled", "--rate", "1000",
                           "--accuracy", "1e-2", "--duration", "0.2", "--perturb", "0.02",
                           "--seed", "1", "--quiet"});
  CHECK_RUN(r, 0, "accuracy 1.0e-02");
  BOOST_TEST(contains(r, "the tolerance (not gated: accuracy above the gating range 1e-4"), r.output);
  BOOST_TEST(!contains(r, "FAILED"), r.output);
  // The bound moved to 1e-2, not further; 1e-4 itself still gates.
  CHECK_RUN(runWalker({"simulate", "--accuracy", "0.02"}), 2,
            "error: --accuracy 0.02: expected a number in [1e-14, 0.01]");
  const Run g = runWalker({"simulate", "--law", "pd", "--accuracy", "1e-4", "--duration", "0.1", "--quiet"});
  BOOST_TEST(g.status == 0, g.output);
  BOOST_TEST(!contains(g, "gating range"), g.output);
  BOOST_TEST(contains(g, ") ok"), g.output);
}

BOOST_AUTO_TEST_CASE(fast_applies_its_preset_and_stays_plausible) {
  for (const char* law : {"pd", "eq22"}) {
    const Run r = runWalker({"simulate", "--fast", "--law", law, "--duration", "0.3", "--perturb",
                             "0.02", "--seed", "1", "--quiet"});
    CHECK_RUN(r, 0, "preset --fast: sampled at 1000 Hz, semi-explicit-euler at a fixed 0.333 ms step");
    BOOST_TEST(contains(r, "real time, 900 steps)"), r.output);  // 0.3 s at 1/3 ms
    BOOST_TEST(contains(r, "sampled at 1000 Hz, ideal tier"), r.output);  // the header: the run's mode
    BOOST_TEST(contains(r, "--fast: "), r.output);                   // speed and residual
    BOOST_TEST(contains(r, "x real time at an energy residual of"), r.output);
    BOOST_TEST(contains(r, "(not gated: "), r.output);
    BOOST_TEST(contains(r, "): yes"), r.output);  // plausible
  }
}

BOOST_AUTO_TEST_CASE(fast_refuses_the_options_it_sets) {
  CHECK_RUN(runWalker({"simulate", "--fast", "--integrator", "cpodes"}), 2,
            "error: --fast sets --integrator");
  CHECK_RUN(runWalker({"simulate", "--fast", "--accuracy", "1e-6"}), 2, "error: --fast sets --accuracy");
  CHECK_RUN(runWalker({"simulate", "--fast", "--rate", "4000"}), 2, "error: --fast sets --rate");
  CHECK_RUN(runWalker({"simulate", "--fast", "--fixed-step", "1e-4"}), 2, "error: --fast sets --fixed-step");
  CHECK_RUN(runWalker({"simulate", "--fast", "--mode", "continuous"}), 2,
            "error: --fast with --mode continuous");
}

// First-order Euler at a fixed step (the loose end of the work-precision study): the step is
// the run's (--fixed-step), printed in the header; a step out of range is refused, named.
BOOST_AUTO_TEST_CASE(euler_runs_at_the_step_it_is_given) {
  const Run r = runWalker({"simulate", "--law", "eq22", "--mode", "sampled", "--rate", "1000",
                           "--integrator", "semi-explicit-euler", "--fixed-step", "2.5e-4",
                           "--accuracy", "1e-2", "--duration", "0.2", "--quiet"});
  CHECK_RUN(r, 0, "integrator semi-explicit-euler, fixed step 0.250 ms (no error control)");
  BOOST_TEST(contains(r, "real time, 800 steps)"), r.output);  // 0.2 s at 0.25 ms: one evaluation each
  BOOST_TEST(contains(r, "): yes"), r.output);      // plausible
  CHECK_RUN(runWalker({"simulate", "--integrator", "semi-explicit-euler", "--fixed-step", "0"}), 2,
            "error: --fixed-step 0: expected a number in [1e-06, 0.01]");
  CHECK_RUN(runWalker({"simulate", "--integrator", "semi-explicit-euler", "--fixed-step", "nan"}), 2,
            "--fixed-step");
  CHECK_RUN(runWalker({"simulate", "--integrator", "rk-merson", "--fixed-step", "1e-4"}), 2,
            "error: --fixed-step: only semi-explicit-euler and semi-explicit-euler2");
  // Likewise a step count per sample that no other integrator takes.
  CHECK_RUN(runWalker({"simulate", "--substeps", "6"}), 2,
            "error: --substeps: only rk-merson-fixed takes steps per control period");
}

BOOST_AUTO_TEST_SUITE_END()

// The non-gating of the energy checks must not reach the checks of recomputed quantities:
// a failed replay still fails the trial, a failed energy balance no longer does.
BOOST_AUTO_TEST_CASE(ungating_keeps_the_recomputed_checks_gating) {
  walker::verify::TrialChecks c;
  c.physics.ran = c.physics.gating = true;
  c.physics.add(2.0, 1.0, 0.5);  // an energy balance beyond its tolerance
  BOOST_TEST(!c.physics.pass);
  BOOST_TEST(!c.gatingPassed());
  walker::verify::ungateEnergyChecks(c);
  BOOST_TEST(c.gatingPassed());
  c.replay.ran = c.replay.gating = true;
  c.replay.add(2.0, 1.0, 0.5);  // a torque that differs from the law's equation
  walker::verify::ungateEnergyChecks(c);
  BOOST_TEST(!c.gatingPassed());
}
