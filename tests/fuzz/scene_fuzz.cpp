// Fuzz target: the scene loader (scene::ParseScene, the parser behind every `--scene` and scene
// file). Contract: a scene whose every number is finite, or an InputError that names the file and
// a line.
#include <cmath>

#include "framework/robotics/scene/scene_loader.hpp"
#include "tests/fuzz/fuzz_contract.hpp"

namespace {

constexpr std::string_view kFile = "fuzz_input.scene.yaml";

bool Finite(const Eigen::Isometry3d& pose) {
  return pose.matrix().allFinite();
}

bool Finite(const ambidex::geometry::PlacedShape& placed) {
  return Finite(placed.pose) && placed.shape.size.allFinite() &&
         (placed.shape.size.array() >= 0).all();
}

/// A loaded scene is one the planner can use: finite poses and sizes, no negative size, finite
/// start values, and a target that exists.
void CheckScene(const ambidex::scene::Scene& scene) {
  using ambidex::fuzz::Require;
  Require(Finite(scene.robot_pose), "a non-finite robot pose");
  for (const auto& value : scene.start)
    Require(std::isfinite(value.value), "a non-finite start value", value.joint);
  for (const auto& body : scene.obstacles)
    Require(Finite(body.shape), "an obstacle with a non-finite pose or a bad size", body.name);
  for (const auto& object : scene.objects) {
    Require(Finite(object.shape), "an object with a non-finite pose or a bad size", object.name);
    for (const auto& set : object.grasps)
      for (const auto& grasp : set.grasps)
        Require(Finite(grasp.tcp_in_object), "a grasp with a non-finite pose", grasp.name);
  }
  Require(scene.target_index < scene.objects.size(), "a target index past the objects");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ambidex;
  const std::string_view text = fuzz::AsText(data, size);
  fuzz::Expect([&] { CheckScene(scene::ParseScene(text, std::string(kFile))); },
               [](std::string_view message) {
                 fuzz::Require(fuzz::NamesPosition(message, kFile),
                               "a scene error that does not name the file and line", message);
               });
  return 0;
}
