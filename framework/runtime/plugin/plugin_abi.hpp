#pragma once
/// @file
/// The binary contract between the plugin loader and a plugin: one versioned `extern "C"` entry
/// point, `ambidex_plugin_v2` (the ABI version is part of the symbol name, as in Cyclone's and
/// ROS's loaders), returning a descriptor whose FIRST field is the ABI version and whose second
/// is the layout fingerprint (abi_layout.hpp). The loader checks both before it reads anything
/// else, so a plugin built against other headers is reported as an ABI mismatch instead of
/// crashing on a changed layout:
///  - no `ambidex_plugin_v2` but an `ambidex_plugin_v1` (or another v<N>): "built against plugin
///    ABI 1, this Ambidex loads ABI 2; rebuild the plugin"; the old entry point is never called;
///  - abi_version != kAbiVersion: the same message with the version the descriptor claims;
///  - layout_fingerprint != kLayoutFingerprint: a layout of a boundary type (Component, ports,
///    parameters, messages, std::string, the libstdc++ ABI, ...) differs although the version is
///    the same: both fingerprints are reported, rebuild the plugin.
///
/// AMBIDEX_REGISTER_PLUGIN also exports the fingerprint and the libstdc++ string ABI as constants
/// (kLayoutSymbol, kStringAbiSymbol), which the loader reads from the file before dlopen(): a
/// plugin built with another `_GLIBCXX_USE_CXX11_ABI` or against other headers is named an ABI
/// mismatch then, instead of failing inside dlopen() on the first symbol the two ABIs mangle
/// differently.
///
/// Plugins do not write this by hand: AMBIDEX_REGISTER_PLUGIN (register.hpp) generates it.
/// History: ABI 1 had no fingerprint; ABI 2 (ReaderBase / WriterBase and TerminationCondition
/// changed layout without a bump) added it and renamed the entry points.
#include <cstdint>
#include <memory>

namespace ambidex::component {
class Component;
struct ComponentOptions;
}  // namespace ambidex::component

namespace ambidex::plugin {

/// Bumped (with kEntrySymbol) whenever the descriptor changes or a boundary type changes layout;
/// the layout fingerprint catches a layout change that was not bumped.
inline constexpr std::uint32_t kAbiVersion = 2;

/// The name of the entry point of ABI version 2 (the version is part of the symbol name too).
inline constexpr const char* kEntrySymbol = "ambidex_plugin_v2";

/// The entry point name of ABI generation `version` without the number: "ambidex_plugin_v".
inline constexpr const char* kEntrySymbolPrefix = "ambidex_plugin_v";

/// The exported std::uint64_t constant holding the plugin's layout fingerprint.
inline constexpr const char* kLayoutSymbol = "ambidex_plugin_v2_layout";
/// The exported std::int32_t constant holding its _GLIBCXX_USE_CXX11_ABI (-1: not libstdc++).
inline constexpr const char* kStringAbiSymbol = "ambidex_plugin_v2_string_abi";
#if defined(_GLIBCXX_USE_CXX11_ABI)
inline constexpr std::int32_t kStringAbi = _GLIBCXX_USE_CXX11_ABI;
#else
inline constexpr std::int32_t kStringAbi = -1;
#endif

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

/// What `ambidex_plugin_v2()` returns. Owned by the plugin; valid while it is loaded.
struct ambidex_plugin_descriptor {
  std::uint32_t abi_version;  ///< must stay the first field; equals ambidex::plugin::kAbiVersion
  /// Must stay the second field (offset 8): the plugin's ambidex::plugin::kLayoutFingerprint
  /// (abi_layout.hpp), compared by the loader.
  std::uint64_t layout_fingerprint;
  const char* name;  ///< the plugin's name, e.g. "example"
  std::uint32_t num_types;
  const ambidex_component_type* types;  ///< num_types entries
};

/// The type of the entry point.
using ambidex_plugin_entry_fn = const ambidex_plugin_descriptor* (*)(void);

}  // extern "C"
