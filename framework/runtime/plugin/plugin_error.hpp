#pragma once
/// @file
/// The one exception of the plugin loader. Every way a plugin can fail to load is a kind, so that
/// `ambidex plugins`, `ambidex run` and the tests can tell "the file is not there" from "it was
/// built against another framework" without parsing messages.
#include <string>
#include <string_view>

#include "framework/common/error.hpp"

namespace ambidex::plugin {

enum class PluginErrorKind {
  kFileNotFound,     ///< no such file, or a name not found on the search path
  kNotAPlugin,       ///< not a shared library, or no `ambidex_plugin_v2` entry point
  kAbiMismatch,      ///< built for another plugin ABI version or layout fingerprint (both named)
  kUndefinedSymbol,  ///< the dynamic linker could not resolve a symbol (demangled in the message)
  kFactoryThrew,     ///< a component's constructor threw while its schema was read
  kDuplicateType,    ///< two plugins (or one, twice) provide the same component type
  kLoadFailed,       ///< any other dlopen failure (e.g. a missing dependency library)
};

/// "file not found", "not an Ambidex plugin", ...: the kind as messages spell it.
const char* ToString(PluginErrorKind kind);

/// A classified plugin failure; what() is "<path>: <kind>: <detail>".
class PluginError final : public Error {
 public:
  /// @param kind the failure class.
  /// @param path the plugin file (or the name that was looked up).
  /// @param detail what exactly went wrong, e.g. "expected ABI version 1, got 99".
  PluginError(PluginErrorKind kind, std::string path, std::string_view detail);

  PluginErrorKind kind() const { return kind_; }
  const std::string& path() const { return path_; }

 private:
  PluginErrorKind kind_;
  std::string path_;
};

}  // namespace ambidex::plugin
