#pragma once
/// @file
/// A generated scene as a scene file in the format of scenes/kitchen.yaml (flow-style entries,
/// poses as xyz + URDF rpy), which LoadScene reads back to the same poses (to 1e-12). The header
/// comment names the family and seed that reproduce it and what the generator checked.
#include <filesystem>
#include <string>

#include "tools/scene_generator/kitchen_generator.hpp"

namespace ambidex::scenegen {

/// The scene file's text. Robot paths are written relative to the folder of `file` (where the
/// text will be saved).
std::string SceneYaml(const GeneratedScene& generated, const std::filesystem::path& file);

/// Writes SceneYaml to `file` (creating its folder). @throws ambidex::Error if it cannot.
void WriteScene(const GeneratedScene& generated, const std::filesystem::path& file);

}  // namespace ambidex::scenegen
