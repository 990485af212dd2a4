#include "framework/runtime/plugin/plugin_error.hpp"

#include <fmt/format.h>

namespace ambidex::plugin {

const char* ToString(PluginErrorKind kind) {
  switch (kind) {
    case PluginErrorKind::kFileNotFound:
      return "file not found";
    case PluginErrorKind::kNotAPlugin:
      return "not an Ambidex plugin";
    case PluginErrorKind::kAbiMismatch:
      return "ABI version mismatch";
    case PluginErrorKind::kUndefinedSymbol:
      return "undefined symbol";
    case PluginErrorKind::kFactoryThrew:
      return "factory threw";
    case PluginErrorKind::kDuplicateType:
      return "duplicate component type";
    case PluginErrorKind::kLoadFailed:
      return "load failed";
  }
  return "?";
}

PluginError::PluginError(PluginErrorKind kind, std::string path, std::string_view detail)
    : Error(fmt::format("{}: {}: {}", path, ToString(kind), detail)),
      kind_(kind),
      path_(std::move(path)) {}

}  // namespace ambidex::plugin
