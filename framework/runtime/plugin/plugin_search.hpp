#pragma once
/// @file
/// Where plugins are found: the directories of AMBIDEX_PLUGIN_PATH (colon separated, in order),
/// then the install directory `<libdir>/ambidex/plugins` next to the libambidex_framework that is
/// running (so an installed tree is relocatable), then, for a framework library in the build
/// tree, the build tree's plugin folder. A file name found in an earlier directory shadows the
/// same name in later ones, so AMBIDEX_PLUGIN_PATH can override an installed plugin.
#include <filesystem>
#include <functional>
#include <string_view>
#include <vector>

namespace ambidex::plugin {

/// The search path as described in the file comment; directories that do not exist are kept
/// (they are skipped when listing). Reads the environment on every call.
std::vector<std::filesystem::path> PluginSearchPath();

/// Every plugin file (`*.so`) in `dirs`, in search order, each file name once (the first wins).
std::vector<std::filesystem::path> ListPluginFiles(const std::vector<std::filesystem::path>& dirs);

class PluginError;

/// Calls `load` on every plugin file of ListPluginFiles(dirs) and collects the PluginErrors it
/// throws, so that one broken plugin never hides the others (any other exception propagates).
std::vector<PluginError> LoadEachPlugin(
    const std::vector<std::filesystem::path>& dirs,
    const std::function<void(const std::filesystem::path&)>& load);

/// Resolves a plugin given by path (contains '/' or ends in ".so") or by name ("example" finds
/// libexample.so, example.so or libambidex_example.so on `dirs`).
/// @throws PluginError kFileNotFound naming the directories searched.
std::filesystem::path FindPlugin(std::string_view name_or_path,
                                 const std::vector<std::filesystem::path>& dirs);

}  // namespace ambidex::plugin
