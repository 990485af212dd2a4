#include "framework/runtime/plugin/plugin_search.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include "framework/runtime/plugin/plugin_error.hpp"

namespace ambidex::plugin {
namespace {

// The file of the shared library this function is compiled into (libambidex_framework.so).
std::filesystem::path FrameworkLibraryFile() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&FrameworkLibraryFile), &info) == 0 ||
      info.dli_fname == nullptr)
    return {};
  std::error_code ec;
  auto file = std::filesystem::weakly_canonical(info.dli_fname, ec);
  return ec ? std::filesystem::path(info.dli_fname) : file;
}

[[maybe_unused]] bool IsUnder(const std::filesystem::path& file, const std::filesystem::path& dir) {
  const auto rel = file.lexically_relative(dir);
  return !rel.empty() && *rel.begin() != "..";
}

}  // namespace

std::vector<std::filesystem::path> PluginSearchPath() {
  std::vector<std::filesystem::path> dirs;
  auto add = [&](const std::filesystem::path& dir) {
    if (!dir.empty() && std::find(dirs.begin(), dirs.end(), dir) == dirs.end()) dirs.push_back(dir);
  };
  if (const char* env = std::getenv("AMBIDEX_PLUGIN_PATH")) {
    std::string_view rest(env);
    while (!rest.empty()) {
      const auto colon = rest.find(':');
      const std::string_view item = rest.substr(0, colon);
      if (!item.empty()) add(std::filesystem::path(std::string(item)));
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  const std::filesystem::path lib = FrameworkLibraryFile();
  if (!lib.empty()) add(lib.parent_path() / "ambidex" / "plugins");
#ifdef AMBIDEX_CONFIGURED_PLUGIN_INSTALL_DIR
  add(std::filesystem::path(AMBIDEX_CONFIGURED_PLUGIN_INSTALL_DIR));
#endif
#if defined(AMBIDEX_CONFIGURED_BINARY_DIR) && defined(AMBIDEX_CONFIGURED_BUILD_PLUGIN_DIR)
  if (!lib.empty() && IsUnder(lib, std::filesystem::path(AMBIDEX_CONFIGURED_BINARY_DIR))) {
    add(std::filesystem::path(AMBIDEX_CONFIGURED_BUILD_PLUGIN_DIR));
  }
#endif
  return dirs;
}

std::vector<std::filesystem::path> ListPluginFiles(const std::vector<std::filesystem::path>& dirs) {
  std::vector<std::filesystem::path> files;
  std::set<std::string> seen;
  for (const auto& dir : dirs) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) continue;
    std::vector<std::filesystem::path> here;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      if (entry.path().extension() == ".so" && entry.is_regular_file(ec))
        here.push_back(entry.path());
    }
    std::sort(here.begin(), here.end());
    for (auto& file : here) {
      if (seen.insert(file.filename().string()).second) files.push_back(std::move(file));
    }
  }
  return files;
}

std::vector<PluginError> LoadEachPlugin(
    const std::vector<std::filesystem::path>& dirs,
    const std::function<void(const std::filesystem::path&)>& load) {
  std::vector<PluginError> errors;
  for (const auto& file : ListPluginFiles(dirs)) {
    try {
      load(file);
    } catch (const PluginError& e) {
      errors.push_back(e);
    }
  }
  return errors;
}

std::filesystem::path FindPlugin(std::string_view name_or_path,
                                 const std::vector<std::filesystem::path>& dirs) {
  const std::string name(name_or_path);
  if (name.find('/') != std::string::npos || name.ends_with(".so")) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(name, ec))
      throw PluginError(PluginErrorKind::kFileNotFound, name, "no such file");
    return name;
  }
  std::string searched;
  for (const auto& dir : dirs) {
    for (const std::string& file :
         {"lib" + name + ".so", name + ".so", "libambidex_" + name + ".so"}) {
      std::error_code ec;
      if (std::filesystem::is_regular_file(dir / file, ec)) return dir / file;
    }
    searched += (searched.empty() ? "" : ":") + dir.string();
  }
  throw PluginError(
      PluginErrorKind::kFileNotFound, name,
      fmt::format("not found on the plugin search path '{}' (set AMBIDEX_PLUGIN_PATH)", searched));
}

}  // namespace ambidex::plugin
