#pragma once
/// @file
/// One loaded plugin shared library (dlopen with RTLD_NOW | RTLD_LOCAL, so every unresolved
/// symbol is reported at load time and plugins never see each other's symbols). Opening
/// classifies every failure into a PluginError; an open library has a valid descriptor.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "framework/runtime/plugin/message_abi.hpp"
#include "framework/runtime/plugin/planner_abi.hpp"
#include "framework/runtime/plugin/plugin_abi.hpp"
#include "framework/runtime/plugin/plugin_error.hpp"

namespace ambidex::plugin {

class PluginLibrary final {
 public:
  /// Loads `file` and reads its descriptor. kAbiMismatch when it exports only an entry point of
  /// another ABI generation (`ambidex_plugin_v1`: "built against plugin ABI 1, this Ambidex
  /// loads ABI 2; rebuild the plugin"), when its descriptor claims another version, or when its
  /// layout fingerprint differs from kLayoutFingerprint (abi_layout.hpp; both are named).
  /// The entry points are first looked up in the file's ELF dynamic symbol table
  /// (elf_symbols.hpp), BEFORE dlopen: a file that is not a native shared library, exports no
  /// `ambidex_plugin_v2`, or exports only another generation of either entry point is refused
  /// without running its static initializers or loading its dependencies. What passes is
  /// dlopen'ed and checked again with dlsym (authoritative).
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
  /// The planner table of the optional `ambidex_planners_v2` entry point, or null when the
  /// plugin provides no planners (planner_abi.hpp). Checked at Open (version, table); its
  /// layout fingerprint is checked by PlannerRegistry, which knows the planner types.
  const ambidex_planner_descriptor* planner_descriptor() const { return planners_; }
  /// The message table of the optional `ambidex_messages_v1` entry point, or null
  /// (message_abi.hpp). Its types are registered (framework/msgs/codec.hpp) while this library
  /// is loaded.
  const ambidex_messages_descriptor* messages_descriptor() const { return messages_; }

 private:
  PluginLibrary(void* handle, std::filesystem::path path,
                const ambidex_plugin_descriptor* descriptor);
  // The checked message table of `handle`, or null without one; closes `handle` and throws a
  // PluginError when it is malformed or of another version or layout.
  static const ambidex_messages_descriptor* ReadMessageTable(void* handle, const std::string& path);
  // @throws PluginError kDuplicateType when a type is the framework's own or malformed.
  void RegisterMessages(const ambidex_messages_descriptor* messages);

  void* handle_;
  std::filesystem::path path_;
  const ambidex_plugin_descriptor* descriptor_;
  const ambidex_planner_descriptor* planners_ = nullptr;
  const ambidex_messages_descriptor* messages_ = nullptr;
};

/// Classifies a dlopen() error text: "undefined symbol" (with the symbol demangled), "not a
/// shared library" (invalid ELF header, file too short) or any other load failure.
PluginError ClassifyDlopenError(const std::string& path, const std::string& dlerror_text);

/// "built against <what> ABI <built>, this Ambidex loads ABI <loads>; rebuild the plugin".
std::string RebuildMessage(std::string_view what, std::uint32_t built, std::uint32_t loads);

/// "<what> layout fingerprint 0x... differs from this Ambidex's 0x... (...); rebuild the
/// plugin ...", naming the header that lists the layouts.
std::string FingerprintMessage(std::string_view what, std::uint64_t plugin_fingerprint,
                               std::uint64_t expected, std::uint32_t abi_version,
                               std::string_view layout_list);

/// The demangled form of an Itanium-mangled C++ symbol, or the symbol unchanged.
std::string Demangle(const std::string& symbol);

}  // namespace ambidex::plugin
