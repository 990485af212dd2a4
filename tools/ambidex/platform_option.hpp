#pragma once
/// @file
/// `--platform` / `--no-platform` of the commands that plan a scene (plan, bench plan): whether
/// the base may drive, over the scene's `platform: free | fixed`. Where it may, the platform
/// joins only where the arm reaches no grasp (planning::PlatformNeeded).
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "framework/robotics/scene/scene_loader.hpp"

namespace ambidex::tools {

struct PlatformOption {
  bool platform = false;
  bool no_platform = false;

  /// Adds both flags (exclusive) to `cmd`.
  void AddTo(CLI::App& cmd) {
    auto* on = cmd.add_flag(
        "--platform", platform,
        "the base may drive (the end-effector file's platform), used where the arm cannot reach");
    cmd.add_flag("--no-platform", no_platform,
                 "the base stays still, even where the scene says platform: free")
        ->excludes(on);
  }

  /// Whether the queries of `scene_file` plan with the platform (params.platform).
  bool Use(const std::string& scene_file, const planning::GraspProblemParams& params) const {
    const bool may_drive = platform || (!no_platform && scene::LoadScene(scene_file).platform_free);
    return may_drive && planning::PlatformNeeded(scene_file, params);
  }
};

}  // namespace ambidex::tools
