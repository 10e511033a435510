// The command line's parts, which apps/walker.cpp's main puts together: per command a
// record of its options, whose constructor adds the command and its options to the CLI11
// app, and whose run() calls the library (apps/simulate.hpp, verification/runner/runner.hpp, ...)
// and maps its result to the exit status.  Wiring only; the executable's own header.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <walker/apps/animate.hpp>
#include <walker/apps/model_commands.hpp>
#include <walker/apps/plot.hpp>
#include <walker/apps/simulate.hpp>
#include <walker/apps/stability.hpp>
#include <walker/core/enum_names.hpp>
#include <walker/verification/runner/falsify.hpp>
#include <walker/verification/runner/runner.hpp>

namespace walker::cli {

/// CLI11's check of an enum option: its names (core/enum_names.hpp), listed by --help
/// as {a,b,c}; a value outside them is refused with the option, the value and the names
/// ("--mode: mode 'x': expected continuous or sampled").
template <typename E>
CLI::Validator enumNamesCheck() {
  std::string desc;
  for (const std::string& n : enumNameList<E>()) desc += (desc.empty() ? "{" : ",") + n;
  return CLI::Validator(
      [](std::string& s) -> std::string {
        try {
          enumParse<E>(s);
          return {};
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
      },
      desc + "}");
}

/// An option whose value is one of an enum's names, parsed into `target` once.
template <typename E>
CLI::Option* addEnumOption(CLI::App* app, const std::string& name, E& target,
                           const std::string& help) {
  return app
      ->add_option_function<std::string>(
          name, [&target](const std::string& s) { target = enumParse<E>(s); }, help)
      ->check(enumNamesCheck<E>())
      ->default_str(enumToString(target));
}

/// The same for an option without a default (empty until given).
template <typename E>
CLI::Option* addEnumOption(CLI::App* app, const std::string& name, std::optional<E>& target,
                           const std::string& help) {
  return app
      ->add_option_function<std::string>(
          name, [&target](const std::string& s) { target = enumParse<E>(s); }, help)
      ->check(enumNamesCheck<E>());
}

/// A seed: a whole number in [0, 2^64 - 1], digits only (CLI11 would wrap "-5" around).
std::uint64_t parseSeed(const char* option, const std::string& s);

/// "pd, eq2, ...": the laws of the table, for the options' help.
std::string lawList();

/// The message and exit status of the exception in flight (call from a catch block): bad
/// input (a refused plugin, report, model file or argument) exits 2, anything else 1.  One
/// place for the commands and the verify worker alike.
int reportError();

/// Each command below is bound to the app it was added to (its options point into it):
/// neither copied nor moved.
struct Command {
  Command() = default;
  Command(const Command&) = delete;
  Command& operator=(const Command&) = delete;
};

/// walker simulate (apps/cli_simulate.cpp).
struct SimulateCommand : Command {
  explicit SimulateCommand(CLI::App& app);
  int run();
  CLI::App* cmd = nullptr;
  apps::SimulateArgs args;
  std::string seed = "0", initial;
  CLI::Option *mode = nullptr, *rate = nullptr, *accuracy = nullptr, *integrator = nullptr,
              *substeps = nullptr, *fixed_step = nullptr;
};

/// walker morphology show|write|validate|export-urdf (apps/cli_model.cpp).
struct MorphologyCommand : Command {
  explicit MorphologyCommand(CLI::App& app);
  int run();
  CLI::App *cmd = nullptr, *show = nullptr, *write = nullptr, *validate = nullptr, *urdf = nullptr;
  std::string src, out;
  bool json = false;
};

/// walker model import-urdf (apps/cli_model.cpp).
struct ModelCommand : Command {
  explicit ModelCommand(CLI::App& app);
  int run();
  CLI::App *cmd = nullptr, *import_urdf = nullptr;
  apps::ImportArgs urdf_args;
};

/// walker laws (apps/cli_model.cpp).
struct LawsCommand : Command {
  explicit LawsCommand(CLI::App& app);
  int run();
  CLI::App* cmd = nullptr;
};

/// walker stability (apps/cli_figures.cpp).
struct StabilityCommand : Command {
  explicit StabilityCommand(CLI::App& app);
  int run();
  CLI::App* cmd = nullptr;
  apps::StabilityArgs args;
};

/// walker falsify (apps/cli_verify.cpp).
struct FalsifyCommand : Command {
  explicit FalsifyCommand(CLI::App& app);
  int run();
  CLI::App* cmd = nullptr;
  verify::FalsifyOptions options;
  std::string seed = "1";
  bool no_random = false;
};

/// walker plot (apps/cli_figures.cpp).
struct PlotCommand : Command {
  explicit PlotCommand(CLI::App& app);
  int run();
  CLI::App* cmd = nullptr;
  std::string csv, out, window, morphology;
  apps::PlotOptions options;
};

/// walker animate (apps/cli_figures.cpp).
struct AnimateCommand : Command {
  explicit AnimateCommand(CLI::App& app);
  int run();
  CLI::App* cmd = nullptr;
  std::string csv, out;
  apps::AnimateOptions options;
};

/// walker verify and walker verify merge (apps/cli_verify.cpp).  `plugins`: the --plugin
/// libraries, which every worker process loads too.
struct VerifyCommand : Command {
  explicit VerifyCommand(CLI::App& app);
  int run(const std::vector<std::string>& plugins);
  CLI::App *cmd = nullptr, *merge = nullptr;
  verify::VerifyOptions options;
  bool quiet = false, no_convergence = false;
  long job = -1;
  std::string laws, shard, seed;
  std::optional<verify::Tier> tier;
  CLI::Option *suite_opt = nullptr, *trials_opt = nullptr, *seed_opt = nullptr,
              *threads_opt = nullptr, *shard_opt = nullptr, *job_opt = nullptr;
  std::vector<std::string> merge_dirs;
  std::string merge_out;
  bool merge_any_version = false;
};

}  // namespace walker::cli
