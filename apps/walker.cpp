// walker: the command-line front end over the model, controller and verification
// libraries.  Thin: parse arguments, call the libraries, print.
//
//   walker simulate   [--morphology P] [--law ID] [--duration T] [--out run.csv] ...
//   walker morphology show|write|validate|export-urdf ...
//   walker model import-urdf ROBOT.urdf --feet LINK,... [--foot-radius R] --out ROBOT.json
//   walker laws
//   walker plot run.csv --out DIR       walker animate run.csv --out run.html
//   walker verify ...                   walker --version
// The commands' options and their runs are apps/cli_*.cpp (apps/cli.hpp); this file puts
// them together: the verify worker, the commands in --help's order, the plugins, the
// dispatch and the exit status.
#include <iostream>
#include <string>
#include <vector>

#include <walker/apps/cli.hpp>
#include <walker/apps/plugins.hpp>
#include <walker/controller/law_table.hpp>
#include <walker/io/files.hpp>
#include <walker/verification/runner/version.hpp>

using namespace walker;

int main(int argc, char** argv) {
  io::installTemporaryCleanup();  // an interrupted command leaves no temporary file behind
  // `walker [--plugin PATH]... verify-worker ARGS`: one job of `walker verify`, run in a
  // process of its own (verify::runWorker; not for use by hand, so not in --help), with the
  // plugins of the `verify` that started it.
  int first = 1;
  std::vector<std::string> worker_plugins;
  while (first + 1 < argc && std::string(argv[first]) == "--plugin") {
    worker_plugins.emplace_back(argv[first + 1]);
    first += 2;
  }
  if (first < argc && std::string(argv[first]) == "verify-worker") {
    try {
      for (const std::string& path : worker_plugins) apps::loadPlugin(path);
      return verify::runWorker(std::vector<std::string>(argv + first + 1, argv + argc));
    } catch (...) {
      return cli::reportError();
    }
  }
  CLI::App app{"Metamorphic Walker: the paper's controllers on a Simbody model, and their "
               "verification"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("walker ") + WALKER_PROJECT_VERSION + " (git " +
                                        verify::buildVersion() + ")");

  std::vector<std::string> plugin_paths;
  app.add_option("--plugin", plugin_paths,
                 "load a shared library of laws (controller/plugin.hpp) before the command; "
                 "repeatable")
      ->type_name("PATH.so");

  cli::SimulateCommand simulate_cmd(app);
  cli::MorphologyCommand morphology_cmd(app);
  cli::ModelCommand model_cmd(app);
  cli::LawsCommand laws_cmd(app);
  cli::StabilityCommand stability_cmd(app);
  cli::FalsifyCommand falsify_cmd(app);
  cli::PlotCommand plot_cmd(app);
  cli::AnimateCommand animate_cmd(app);
  cli::VerifyCommand verify_cmd(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const std::string& path : plugin_paths) {
      const apps::LoadedPlugin p = apps::loadPlugin(path);
      std::cerr << "walker: plugin " << p.name << " " << p.version << " (" << p.path
                << "): law" << (p.laws.size() > 1 ? "s" : "");
      for (control::LawId id : p.laws) std::cerr << " " << control::toString(id);
      std::cerr << "\n";
    }
  } catch (const apps::PluginError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  try {
    if (*simulate_cmd.cmd) return simulate_cmd.run();
    if (*falsify_cmd.cmd) return falsify_cmd.run();
    if (*verify_cmd.cmd) return verify_cmd.run(plugin_paths);
    if (*laws_cmd.cmd) return laws_cmd.run();
    if (*stability_cmd.cmd) return stability_cmd.run();
    if (*model_cmd.cmd) return model_cmd.run();
    if (*plot_cmd.cmd) return plot_cmd.run();
    if (*animate_cmd.cmd) return animate_cmd.run();
    if (*morphology_cmd.cmd) return morphology_cmd.run();
  } catch (...) {
    return cli::reportError();
  }
  return 0;
}
