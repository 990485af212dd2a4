#pragma once
/// @file
/// The message types of the plugins on the search path, for the commands that handle messages
/// by type name (topic, record, log, replay): a plugin's own types (AMBIDEX_REGISTER_MESSAGES)
/// are known while it is loaded, so these commands load the plugins once and keep them loaded.
/// A plugin that does not load is a debug line here: `ambidex plugins` reports it.
#include <string_view>

#include <spdlog/spdlog.h>

#include "framework/msgs/codec.hpp"
#include "framework/runtime/plugin/component_registry.hpp"
#include "framework/runtime/plugin/plugin_search.hpp"

namespace ambidex::tools {

/// Loads the plugins on the search path, once per process; they stay loaded until it exits.
inline void LoadPluginMessageTypes() {
  // Never destroyed: the codecs it registers are read until the process ends.
  [[maybe_unused]] static const plugin::ComponentRegistry* plugins = [] {
    auto* registry = new plugin::ComponentRegistry;
    for (const auto& e : registry->LoadAll(plugin::PluginSearchPath()))
      spdlog::debug("plugin skipped: {}", e.what());
    return registry;
  }();
}

/// The codec of `type_name`: the framework's, else a plugin's (loading the plugins if needed);
/// nullptr when no one defines it.
inline const msgs::MessageCodec* FindMessageType(std::string_view type_name) {
  if (const msgs::MessageCodec* codec = msgs::FindCodec(type_name)) return codec;
  LoadPluginMessageTypes();
  return msgs::FindCodec(type_name);
}

}  // namespace ambidex::tools
