// walker stability, walker plot and walker animate: their options, then the analysis and
// the figures (apps/stability.hpp, apps/plot.hpp, apps/animate.hpp).
#include <walker/apps/cli.hpp>

#include <iostream>

#include <walker/model/morphology.hpp>

namespace walker::cli {

StabilityCommand::StabilityCommand(CLI::App& app) {
  cmd = app.add_subcommand(
      "stability", "The law's equilibrium and the eigenvalues of the linearized closed loop there");
  cmd->add_option("--morphology", args.morphology, "preset name or model file")->capture_default_str();
  cmd->add_option("--law", args.law, "control law id")->capture_default_str();
  cmd->add_option("--controller", args.controller, "controller JSON file (gains)");
  addEnumOption(cmd, "--mechanics", args.run.mechanics,
                "compliant, fixed-base or rotation-locked (walker simulate --help)");
  addEnumOption(cmd, "--pss", args.run.pss, "PSS form (continuous mode: regularized)");
  cmd->add_option("--eps", args.run.eps, "PSS threshold epsilon [rad/s]")->capture_default_str();
  cmd->add_option("--modes", args.modes, "eigenvalues to print")->capture_default_str();
  cmd->add_option("--observe", args.observe,
                  "simulate this long [s] from the equilibrium displaced along the dominant "
                  "mode and fit its growth rate (the check of the eigenvalue)");
  cmd->add_option("--map-kp", args.map_kp, "a map over K_P: LO:HI:N, log-spaced (with --map-kd)");
  cmd->add_option("--map-kd", args.map_kd, "and over K_D: LO:HI:N");
  cmd->add_option("--out", args.out, "directory for the map (stability_map.csv, .png)");
}

int StabilityCommand::run() { return apps::runStability(args, std::cout); }

PlotCommand::PlotCommand(CLI::App& app) {
  cmd = app.add_subcommand("plot", "Draw the paper's figures (Figs. 3-11) from a simulate CSV");
  cmd->add_option("csv", csv, "CSV written by walker simulate --out")->required();
  cmd->add_option("--out", out, "output directory for the PNGs")->required();
  cmd->add_option("--pss-budget", options.pss_budget, "draw the PSS budget in Fig. 9 [N m]");
  cmd->add_option("--kp", options.kp_nominal, "K_P,nom for Fig. 11's effective gain [N m/rad]");
  cmd->add_option("--window", window, "only the time window T0:T1 [s], e.g. 5:7");
  cmd->add_option("--morphology", morphology,
                  "the run's model file, for a robot whose legs are not the walker's (which "
                  "joints belong to which right leg)");
}

int PlotCommand::run() {
  if (!window.empty()) options.window = apps::parseWindow(window);
  if (!morphology.empty()) options.right_legs = apps::plotLegs(model::loadMorphology(morphology));
  return apps::plotRun(csv, out, std::cout, options);
}

AnimateCommand::AnimateCommand(CLI::App& app) {
  cmd = app.add_subcommand(
      "animate", "Write a self-contained HTML page that plays a simulate CSV in 3-D");
  cmd->add_option("csv", csv, "CSV written by walker simulate --out")->required();
  cmd->add_option("--out", out, "output HTML file")->required();
  cmd->add_option("--morphology", options.morphology,
                  "the run's morphology (preset or file; default: the .morphology.json "
                  "that simulate wrote beside the CSV)");
}

int AnimateCommand::run() { return apps::animateRun(csv, out, std::cout, options); }

}  // namespace walker::cli
