/// `ambidex scene <subcommand>`: scene files. `scene generate --seed N [--family F] -o FILE`
/// writes a generated kitchen (tools/scene_generator/kitchen_generator.hpp) and prints what the
/// generator checked (the family, the reachable grasps, whether the head sees the target); with
/// --json as one object. Exit 0 on success, 2 for bad input (unknown family, unwritable file, no
/// scene within the draw budget). Further subcommands add themselves under "scene" from their
/// own files (command_scene_check.cpp).
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framework/common/error.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/ambidex/number_option.hpp"
#include "tools/demo/data_path.hpp"
#include "tools/scene_generator/kitchen_generator.hpp"
#include "tools/scene_generator/scene_yaml.hpp"

namespace ambidex::tools {
namespace {

struct GenerateOptions {
  std::uint64_t seed = 1;
  std::string family = "open";
  std::string output;
  std::string robot = demo::DataPath("robots/armar3/armar3.urdf").string();
  std::string eef = demo::DataPath("robots/armar3/armar3.eef.yaml").string();
  bool json = false;
};

int Generate(const GenerateOptions& o) {
  scenegen::KitchenParams params;
  params.robot = o.robot;
  params.end_effectors = o.eef;
  const scenegen::GeneratedScene g =
      scenegen::GenerateKitchen(scenegen::ParseFamily(o.family), o.seed, params);
  scenegen::WriteScene(g, o.output);
  std::size_t reachable = 0;
  for (const auto& [eef, grasps] : g.reachable)
    reachable += grasps.size();
  if (o.json) {
    nlohmann::json j = {{"file", o.output},
                        {"family", o.family},
                        {"seed", o.seed},
                        {"draws", g.draws},
                        {"target_in_view", g.target_in_view},
                        {"reachable", g.reachable}};
    fmt::print("{}\n", j.dump());
  } else {
    fmt::print("{}: {} kitchen, seed {}: {} reachable grasps, target {} the start view\n", o.output,
               o.family, o.seed, reachable, g.target_in_view ? "in" : "out of");
  }
  return kExitOk;
}

void Setup(CLI::App& root, int& exit_code) {
  CLI::App* scene = root.add_subcommand("scene", "Scene files: generate (and check)");
  scene->require_subcommand(1);
  CLI::App* gen = scene->add_subcommand(
      "generate",
      "Write a seeded, paper-like kitchen of a family, with the grasps of the rule per "
      "shape; the family's promise is checked on the robot");
  auto o = std::make_shared<GenerateOptions>();
  AddNumber(*gen, "--seed", o->seed, "seed (default 1)", kSeeds);
  gen->add_option("--family", o->family,
                  "open, cluttered, one_side_blocked, narrow, unreachable or far (default open)");
  gen->add_option("-o,--output", o->output, "the scene file to write")->required();
  gen->add_option("--robot", o->robot, "URDF (default robots/armar3/armar3.urdf)");
  gen->add_option("--eef", o->eef, "end-effector file (default robots/armar3/armar3.eef.yaml)");
  gen->add_flag("--json", o->json, "print what was generated as one JSON object");
  gen->callback([o, &exit_code] { exit_code = Generate(*o); });
}

}  // namespace
}  // namespace ambidex::tools

AMBIDEX_COMMAND(scene, ambidex::tools::Setup);
