#pragma once
/// @file
/// Where the `ambidex` tool finds its data (robots/, scenes/): in `<prefix>/share/ambidex` when it
/// runs from an installed prefix, else in the source tree it was built from. So an installed tool
/// runs `ambidex demo` or `ambidex bench grasp` with no source tree, and a build-tree tool runs
/// them from any directory.
#include <filesystem>
#include <string_view>

namespace ambidex::demo {

/// `relative` (e.g. "robots/armar3/armar3.urdf") in the data folder: `../share/ambidex` beside
/// the running executable when that holds scenes/grasp_demo.yaml, else the source tree.
std::filesystem::path DataPath(std::string_view relative);

}  // namespace ambidex::demo
