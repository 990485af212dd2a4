/// `ambidex scene check SCENE [--depth M] [--json]`: the grasp checks of a scene file
/// (planning::CheckGrasps, grasp_check.hpp): every grasp whose TCP lies inside its object, and
/// every grasp whose palm or wrist geometry (the hand's non-contact shapes) penetrates the object
/// deeper than M metres (default 0.005), each named with its end effector, file:line:col and
/// depth. Exit 1 when there is any warning, 0 when there is none, 2 for bad input (an unreadable
/// scene, robot or end-effector file, with file:line:col as the loaders give it).
///
/// `scene` itself (with `generate`) is created by command_scene.cpp, registered before this file
/// (commands register in name order); this adds `check` to it.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "components/motion_planning/grasp_check.hpp"
#include "framework/robotics/scene/scene_loader.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/ambidex/number_option.hpp"

namespace ambidex::tools {
namespace {

struct SceneCheckOptions {
  std::string scene;
  double depth = planning::GraspCheckParams{}.max_depth;
  bool json = false;
};

nlohmann::json WarningJson(const planning::GraspWarning& w, const planning::GraspCheckParams& p) {
  nlohmann::json j = {{"issue", w.IssueName()},   {"eef", w.eef},     {"grasp", w.grasp},
                      {"object", w.object},       {"file", w.file},   {"line", w.where.line},
                      {"column", w.where.column}, {"depth", w.depth}, {"message", w.Message(p)}};
  if (!w.shape.empty()) j["shape"] = w.shape;
  return j;
}

int RunSceneCheck(const SceneCheckOptions& o) {
  planning::GraspCheckParams params;
  params.max_depth = o.depth;
  params.Validate();
  const scene::Scene scene = scene::LoadScene(o.scene);
  const std::vector<planning::GraspWarning> warnings = planning::CheckGrasps(scene, params);
  std::size_t grasps = 0;
  for (const scene::Object& object : scene.objects) {
    for (const scene::GraspSet& set : object.grasps)
      grasps += set.grasps.size();
  }
  if (o.json) {
    nlohmann::json list = nlohmann::json::array();
    for (const planning::GraspWarning& w : warnings)
      list.push_back(WarningJson(w, params));
    const nlohmann::json j = {{"scene", o.scene},
                              {"max_depth", params.max_depth},
                              {"grasps", grasps},
                              {"warnings", list}};
    std::printf("%s\n", j.dump().c_str());
  } else {
    for (const planning::GraspWarning& w : warnings)
      std::printf("warning: %s\n", w.Message(params).c_str());
    std::printf("%s: %zu grasps checked, %zu warning%s\n", o.scene.c_str(), grasps, warnings.size(),
                warnings.size() == 1 ? "" : "s");
  }
  return warnings.empty() ? kExitOk : kExitFailed;
}

void Setup(CLI::App& root, int& exit_code) {
  CLI::App* scene = nullptr;
  try {
    scene = root.get_subcommand("scene");
  } catch (const CLI::OptionNotFound&) {  // built without command_scene.cpp
    scene = root.add_subcommand("scene", "Scene files: check");
    scene->require_subcommand(1);
  }
  auto o = std::make_shared<SceneCheckOptions>();
  CLI::App* check = scene->add_subcommand(
      "check",
      "Warn about every grasp whose TCP lies inside its object or whose palm or wrist "
      "penetrates it (exit 1 when there is any)");
  check->add_option("scene", o->scene, "scene file (YAML)")->required();
  AddNumber(*check, "--depth", o->depth,
            fmt::format("warn when the palm or wrist penetrates the object deeper than this, "
                        "metres (default {})",
                        planning::GraspCheckParams{}.max_depth),
            InRange(0.0, 1.0));
  check->add_flag("--json", o->json, "print one JSON object");
  check->callback([o, &exit_code] { exit_code = RunSceneCheck(*o); });
}

}  // namespace
}  // namespace ambidex::tools

AMBIDEX_COMMAND(scene_check, ambidex::tools::Setup);
