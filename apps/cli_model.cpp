// walker morphology, walker model import-urdf and walker laws: their options, then the
// model library's calls (apps/model_commands.hpp, model/urdf.hpp).
#include <walker/apps/cli.hpp>

#include <iostream>

#include <walker/io/files.hpp>
#include <walker/model/urdf.hpp>

namespace walker::cli {

MorphologyCommand::MorphologyCommand(CLI::App& app) {
  cmd = app.add_subcommand("morphology", "Show, write, validate or export morphologies");
  cmd->require_subcommand(1);
  show = cmd->add_subcommand("show", "Print bodies, joints, limits and total mass");
  show->add_option("morphology", src, "preset name or JSON file")->required();
  show->add_flag("--json", json, "print the morphology as JSON");
  write = cmd->add_subcommand("write", "Write a preset to a file for editing");
  write->add_option("preset", src, "preset name")->required();
  write->add_option("file", out, "output JSON file")->required();
  validate = cmd->add_subcommand("validate", "Validate a morphology file");
  validate->add_option("file", src, "JSON file or preset")->required();
  urdf = cmd->add_subcommand("export-urdf", "Write the morphology as URDF");
  urdf->add_option("morphology", src, "preset name or JSON file")->required();
  urdf->add_option("out", out, "output .urdf file")->required();
}

int MorphologyCommand::run() {
  if (*show) return apps::printMorphology(model::loadMorphology(src), json, std::cout), 0;
  if (*write) {
    const std::string text = model::presetJson(src);  // before the output is touched
    io::writeFileAtomically(out, text);
    std::cout << "wrote preset " << src << " to " << out << "\n";
    return 0;
  }
  if (*validate) {
    const model::Morphology m = model::loadMorphology(src);
    std::cout << src << ": valid (" << m.footCount() << (m.isRobot() ? " feet, " : " legs, ")
              << m.jointCount()
              << " joints, " << m.totalMass() << " kg)\n";
    return 0;
  }
  if (*urdf) {
    io::refuseOverwritingInputs(out, {src}, "export-urdf");
    model::writeUrdf(model::loadMorphology(src), out);
    std::cout << "wrote " << out << "\n";
  }
  return 0;
}

ModelCommand::ModelCommand(CLI::App& app) {
  cmd = app.add_subcommand("model", "Bring your own robot: import a URDF");
  cmd->require_subcommand(1);
  urdf_args.options.contact = model::preset("arachnid").contact;
  import_urdf = cmd->add_subcommand(
      "import-urdf", "Write a model file (for any --morphology) from a URDF robot");
  import_urdf->add_option("urdf", urdf_args.urdf, "the URDF file")->required();
  import_urdf->add_option("--feet", urdf_args.feet, "the foot links, comma-separated, in foot order")
      ->required();
  import_urdf->add_option("--foot-radius", urdf_args.options.foot_radius,
                          "foot sphere radius for a foot link without a collision sphere [m]");
  import_urdf->add_option("--out", urdf_args.out, "the model file to write (JSON)")->required();
  import_urdf->add_option("--name", urdf_args.options.name,
                          "the model's name (default: the URDF robot's)");
  import_urdf->add_option("--posture", urdf_args.posture,
                          "standing joint values JOINT=VALUE,... (default: 0, or the nearer "
                          "limit when 0 is outside a joint's limits)");
  model::Contact& ic = urdf_args.options.contact;
  import_urdf->add_option("--stiffness", ic.stiffness, "effective Hertz modulus E* [Pa]")
      ->capture_default_str();
  import_urdf->add_option("--dissipation", ic.dissipation, "Hunt-Crossley dissipation [s/m]")
      ->capture_default_str();
  import_urdf->add_option("--static-friction", ic.static_friction, "static friction coefficient")
      ->capture_default_str();
  import_urdf->add_option("--dynamic-friction", ic.dynamic_friction, "dynamic friction coefficient")
      ->capture_default_str();
  import_urdf->add_option("--viscous-friction", ic.viscous_friction, "viscous friction [s/m]")
      ->capture_default_str();
  import_urdf->add_option("--transition-velocity", ic.transition_velocity,
                          "Stribeck transition velocity [m/s]")->capture_default_str();
  import_urdf->add_option("--ground-height", urdf_args.options.ground.height, "z of the ground [m]")
      ->capture_default_str();
}

int ModelCommand::run() { return *import_urdf ? apps::runImportUrdf(urdf_args, std::cout) : 0; }

LawsCommand::LawsCommand(CLI::App& app) {
  cmd = app.add_subcommand("laws", "List the control laws with equation, kind and claim");
}

int LawsCommand::run() { return apps::printLaws(std::cout), 0; }

}  // namespace walker::cli
