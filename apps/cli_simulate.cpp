// walker simulate: its options into apps::SimulateArgs, the --fast preset applied, then
// apps::runSimulate (or, with --initial, apps::replayRow).
#include <walker/apps/cli.hpp>

#include <iostream>
#include <utility>

namespace walker::cli {

SimulateCommand::SimulateCommand(CLI::App& app) {
  cmd = app.add_subcommand("simulate", "Simulate the walker under a control law");
  cmd->add_option("--morphology", args.morphology, "preset name (mammal, arachnid) or JSON file")
      ->capture_default_str();
  cmd->add_option("--law", args.law, "control law id: " + lawList())->capture_default_str();
  mode = addEnumOption(cmd, "--mode", args.run.mode, "continuous or sampled");
  addEnumOption(cmd, "--start", args.start,
                "standing (feet pressed in by the static load, at the posture), touching (the "
                "lowest foot just touching), equilibrium (the law's own static equilibrium)");
  addEnumOption(cmd, "--mechanics", args.run.mechanics,
                "the robot (compliant), or a referee's control: fixed-base (base locked, no "
                "ground), rotation-locked (base orientation held, compliant feet), "
                "rigid-feet (each foot's sphere centre held by a constraint, no compliant "
                "contact; the laws that feed contact forces back run sampled only)");
  rate = cmd->add_option("--rate", args.run.rate_hz,
                         "sampled mode control rate [Hz] (default 4000; 1000 in the "
                         "realistic tier)");
  addEnumOption(cmd, "--tier", args.run.tier,
                "ideal (exact measurement) or realistic (sampled, torque/speed limits, "
                "encoders, estimated GAF)");
  addEnumOption(cmd, "--gaf", args.run.gaf, "realistic tier's GAF source");
  addEnumOption(cmd, "--pss", args.run.pss, "PSS form");
  cmd->add_option("--eps", args.run.eps, "PSS threshold epsilon [rad/s]")->capture_default_str();
  cmd->add_option("--pss-budget", args.run.pss_budget, "per-joint PSS torque budget [N m], 0 = off")
      ->capture_default_str();
  cmd->add_option("--duration", args.run.duration, "simulated time [s]")->capture_default_str();
  cmd->add_option("--output-interval", args.run.output_interval, "CSV row spacing [s]")
      ->capture_default_str();
  accuracy =
      cmd->add_option("--accuracy", args.run.accuracy,
                      "integrator accuracy (up to 1e-4 the energy checks gate; up to 1e-2 for "
                      "exploratory runs, where they report only)")
          ->capture_default_str();
  integrator = addEnumOption(
      cmd, "--integrator", args.run.integrator,
      "default: cpodes in continuous mode, rk-merson in sampled mode; rk-merson-fixed "
      "(sampled): fixed steps with a step-doubling error estimate");
  substeps = cmd->add_option("--substeps", args.run.substeps,
                             "rk-merson-fixed: steps per control period (even)")
                 ->capture_default_str();
  fixed_step = cmd->add_option("--fixed-step", args.run.fixed_step,
                               "semi-explicit-euler and semi-explicit-euler2: the fixed step [s]")
                   ->capture_default_str();
  cmd->add_flag("--fast", args.fast,
                "preset for gait and gain iteration: " + verify::fastText() +
                    ", the cheapest to 1e-3 m over 1 s of stance (benchmarks/README.md); energy "
                    "checks report, not gate");
  cmd->add_option("--out", args.out, "CSV file of the trajectory (columns: README.md)");
  cmd->add_option("--max-wall", args.run.max_wall_seconds,
                  "wall-time budget [s]: the run stops there, exit status 1")
      ->capture_default_str();
  cmd->add_option("--seed", seed, "seed of the start perturbation")->capture_default_str();
  cmd->add_option("--perturb", args.perturb, "start perturbation: joint angles +-P rad, rates "
                                             "+-10P rad/s")->capture_default_str();
  cmd->add_option("--drop", args.drop, "start with the lowest foot this high above ground [m]")
      ->capture_default_str();
  cmd->add_flag("--torque-limits", args.run.torque_limits, "clamp torques to the joints' limits");
  cmd->add_option("--velocity-cutoff", args.run.sensors.velocity_cutoff_hz,
                  "realistic tier: cut-off of the encoder rate filter [Hz]")->capture_default_str();
  cmd->add_option("--accel-cutoff", args.run.sensors.accel_cutoff_hz,
                  "realistic tier: cut-off of the CoM acceleration filter [Hz]")
      ->capture_default_str();
  cmd->add_option("--encoder-bits", args.run.sensors.encoder_bits,
                  "realistic tier: encoder bits per turn")
      ->capture_default_str();
  cmd->add_option("--stance-band", args.run.sensors.stance_band,
                  "realistic tier, encoder GAF: feet within this height of the lowest are "
                  "stance feet [m]")->capture_default_str();
  addEnumOption(cmd, "--gait", args.reference.gait,
                "crawl: the crawl gait (one leg in swing at a time); default: hold the posture");
  cmd->add_option("--step-length", args.reference.gait_params.step_length,
                  "crawl stride of a foot [m]")
      ->capture_default_str();
  cmd->add_option("--step-height", args.reference.gait_params.step_height, "crawl foot lift [m]")
      ->capture_default_str();
  cmd->add_option("--period", args.reference.gait_params.period, "crawl cycle period [s]")
      ->capture_default_str();
  cmd->add_option("--duty", args.reference.gait_params.duty_factor, "crawl duty factor")
      ->capture_default_str();
  cmd->add_option("--sway", args.reference.gait_params.sway,
                  "crawl lateral body sway away from the swinging side [m] (wave gait; 0: none)")
      ->capture_default_str();
  cmd->add_option("--reconfigure", args.reconfigure,
                  "FROM:TO@Ts: start as morphology FROM, blend the posture (and gait) into TO's "
                  "from time T, e.g. mammal:arachnid@5s");
  cmd->add_option("--reconfigure-duration", args.reference.blend_duration, "blend duration [s]")
      ->capture_default_str();
  cmd->add_option("--plot", args.plot_dir, "also draw the paper's figures from --out into DIR");
  cmd->add_option("--animate", args.animate, "also write the run's 3-D animation (HTML) to FILE");
  cmd->add_flag("--quiet", args.quiet, "no progress line on stderr");
  cmd->add_option("--initial", initial,
                  "replay a start written by walker falsify (OUT/worst.json): its suite, law, "
                  "run and State; only --out applies; exit 1 unless the row's robustness is "
                  "reproduced");
  cmd->add_option("--controller", args.controller,
                  "controller JSON file: gains and law (36) parameters (README.md)");
}

int SimulateCommand::run() {
  if (!initial.empty()) return apps::replayRow(initial, args.out, std::cout);
  if (args.fast) {
    for (const auto& [opt, name] : {std::pair{accuracy, "--accuracy"}, {integrator, "--integrator"},
                                    {substeps, "--substeps"}, {fixed_step, "--fixed-step"},
                                    {rate, "--rate"}})
      if (opt->count() > 0)
        throw std::invalid_argument(std::string("--fast sets ") + name + " (its preset: " +
                                    verify::fastText() + "): give one or the other");
    if (args.run.mode != host::Mode::sampled && mode->count() > 0)
      throw std::invalid_argument("--fast with --mode continuous: the preset is " +
                                  verify::fastText() + "; leave out --mode");
    verify::applyFast(args.run);
  }
  const bool stepped = args.run.integrator && sim::takesFixedStep(*args.run.integrator);
  if (fixed_step->count() > 0 && !stepped)
    throw std::invalid_argument("--fixed-step: only semi-explicit-euler and semi-explicit-euler2 "
                                "take a fixed step (give --integrator one of them)");
  if (substeps->count() > 0 && args.run.integrator != sim::IntegratorKind::rk_merson_fixed)
    throw std::invalid_argument("--substeps: only rk-merson-fixed takes steps per control period "
                                "(give --integrator rk-merson-fixed)");
  if (args.run.tier == verify::Tier::realistic && !*rate) args.run.rate_hz = 1000;
  args.seed = parseSeed("--seed", seed);
  return apps::runSimulate(args, std::cout);
}

}  // namespace walker::cli
