#pragma once
/// @file
/// The binary contract between the plugin loader and a plugin: one `extern "C"` entry point,
/// `ambidex_plugin_v1`, returning a descriptor whose FIRST field is the ABI version. The loader
/// reads that field before anything else, so a plugin built against another framework version is
/// reported as an ABI mismatch instead of crashing on a changed layout.
///
/// Plugins do not write this by hand: AMBIDEX_REGISTER_PLUGIN (register.hpp) generates it.
/// The factories return C++ objects, so a plugin must be built with the same compiler ABI and
/// the same libstdc++ as the framework (the ABI version covers the Ambidex layouts only).
#include <cstdint>
#include <memory>

namespace ambidex::component {
class Component;
struct ComponentOptions;
}  // namespace ambidex::component

namespace ambidex::plugin {

/// Bumped whenever the descriptor, ComponentOptions or the Component base changes layout.
inline constexpr std::uint32_t kAbiVersion = 1;

/// The name of the entry point of ABI version 1 (the version is part of the symbol name too).
inline constexpr const char* kEntrySymbol = "ambidex_plugin_v1";

/// Builds one component. Called with `options.runtime == nullptr` by the loader to read the
/// schema (the constructor only declares parameters and ports), and with a runtime by `run`.
using ComponentFactory =
    std::unique_ptr<component::Component> (*)(const component::ComponentOptions&);

}  // namespace ambidex::plugin

extern "C" {

/// One component type a plugin provides.
struct ambidex_component_type {
  const char* type;         ///< "namespace::Name", unique over all loaded plugins
  const char* description;  ///< one sentence for `ambidex plugins`; may be ""
  ambidex::plugin::ComponentFactory factory;
};

/// What `ambidex_plugin_v1()` returns. Owned by the plugin; valid while it is loaded.
struct ambidex_plugin_descriptor {
  std::uint32_t abi_version;  ///< must stay the first field; equals ambidex::plugin::kAbiVersion
  const char* name;           ///< the plugin's name, e.g. "example"
  std::uint32_t num_types;
  const ambidex_component_type* types;  ///< num_types entries
};

/// The type of the entry point.
using ambidex_plugin_entry_fn = const ambidex_plugin_descriptor* (*)(void);

}  // extern "C"
