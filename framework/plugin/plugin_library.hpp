#pragma once
/// @file
/// One loaded plugin shared library (dlopen with RTLD_NOW | RTLD_LOCAL, so every unresolved
/// symbol is reported at load time and plugins never see each other's symbols). Opening
/// classifies every failure into a PluginError; an open library has a valid descriptor.
#include <filesystem>
#include <memory>
#include <string>

#include "framework/plugin/planner_abi.hpp"
#include "framework/plugin/plugin_abi.hpp"
#include "framework/plugin/plugin_error.hpp"

namespace ambidex::plugin {

class PluginLibrary final {
 public:
  /// Loads `file` and reads its descriptor.
  /// @throws PluginError kFileNotFound, kNotAPlugin, kAbiMismatch, kUndefinedSymbol or kLoadFailed.
  static std::shared_ptr<PluginLibrary> Open(const std::filesystem::path& file);

  /// Unloads the library: every component it created must be destroyed before.
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;

  const ambidex_plugin_descriptor& descriptor() const { return *descriptor_; }
  const std::filesystem::path& path() const { return path_; }
  /// The plugin's name from its descriptor ("example").
  std::string name() const { return descriptor_->name ? descriptor_->name : ""; }
  /// The planner table of the optional `ambidex_planners_v1` entry point, or null when the
  /// plugin provides no planners (planner_abi.hpp). Checked at Open (version, table).
  const ambidex_planner_descriptor* planner_descriptor() const { return planners_; }

 private:
  PluginLibrary(void* handle, std::filesystem::path path,
                const ambidex_plugin_descriptor* descriptor);

  void* handle_;
  std::filesystem::path path_;
  const ambidex_plugin_descriptor* descriptor_;
  const ambidex_planner_descriptor* planners_ = nullptr;
};

/// Classifies a dlopen() error text: "undefined symbol" (with the symbol demangled), "not a
/// shared library" (invalid ELF header, file too short) or any other load failure.
PluginError ClassifyDlopenError(const std::string& path, const std::string& dlerror_text);

/// The demangled form of an Itanium-mangled C++ symbol, or the symbol unchanged.
std::string Demangle(const std::string& symbol);

}  // namespace ambidex::plugin
