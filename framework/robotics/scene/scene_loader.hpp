#pragma once
/// @file
/// Loading scene files (docs/scene-format.md, a contract): YAML parsed with yaml-cpp, every
/// error an ambidex::InputError whose message starts with `file:line:col: `. Checks that need the
/// robot's files (end-effector names, joint names) are separate functions, so the loader itself
/// needs nothing but the scene file.
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "framework/robotics/scene/scene.hpp"

namespace ambidex::scene {

/// Reads and validates a scene file.
/// @param file path of the scene; `robot` and `end_effectors` are resolved against its folder.
/// @throws ambidex::InputError with `file:line:col` for an unreadable file, a YAML syntax error,
///   an unknown or missing key, a duplicate key or name, zero or two shape keys, a negative or zero
///   size, a malformed pose, a non-number, or a target that is not one of the objects.
Scene LoadScene(const std::filesystem::path& file);

/// Parses scene text as if it had been read from `file` (used for messages and relative paths).
/// @throws ambidex::InputError as LoadScene.
Scene ParseScene(std::string_view text, const std::filesystem::path& file);

/// Checks that every grasp set names an end effector of the robot.
/// @param eef_names the robot's end-effector names (from its eef file).
/// @throws ambidex::InputError with `file:line:col` of the first unknown end-effector key.
void ValidateEndEffectors(const Scene& scene, std::span<const std::string> eef_names);

/// Checks that every joint of the start configuration is one of the robot's joints.
/// @throws ambidex::InputError with `file:line:col` of the first unknown joint.
void ValidateJoints(const Scene& scene, std::span<const std::string> joint_names);

}  // namespace ambidex::scene
