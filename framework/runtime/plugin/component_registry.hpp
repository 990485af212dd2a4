#pragma once
/// @file
/// The component types known to a process: type name -> factory + schema. Plugins fill it (the
/// schema is read once at load time by constructing the component with `runtime == nullptr` and
/// calling Schema(), so what `ambidex plugins` shows is what the constructor declares); tests
/// may add hand-made schemas. The graph validator reads schemas from it and `ambidex run`
/// creates components through it.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "framework/runtime/component/component_options.hpp"
#include "framework/runtime/component/component_schema.hpp"
#include "framework/runtime/plugin/plugin_abi.hpp"
#include "framework/runtime/plugin/plugin_error.hpp"

namespace ambidex::plugin {

class PluginLibrary;

/// Not thread-safe: fill it first, then read it from any thread.
/// Lifetime: components created through it must be destroyed before the registry (their code
/// lives in the plugin libraries the registry keeps loaded).
class ComponentRegistry final {
 public:
  ComponentRegistry();
  ~ComponentRegistry();
  ComponentRegistry(const ComponentRegistry&) = delete;
  ComponentRegistry& operator=(const ComponentRegistry&) = delete;

  /// Registers a type from a schema (schema.type is the key); `factory` may be null for a
  /// schema-only entry (validation tests).
  /// @throws PluginError kDuplicateType if schema.type is registered already.
  void Add(component::ComponentSchema schema, ComponentFactory factory = nullptr);

  /// Loads one plugin file and registers all its types, or none of them on failure.
  /// @throws PluginError of any kind (see PluginLibrary::Open), kFactoryThrew when reading a
  ///         schema throws, kDuplicateType naming both plugins.
  void LoadPlugin(const std::filesystem::path& file);

  /// Loads every plugin file found in `dirs` (see ListPluginFiles) and returns the failures
  /// (the plugins that load are registered; one broken plugin does not hide the others). The
  /// failures and the folders are kept (skipped(), searched()) for the unknown-type error.
  std::vector<PluginError> LoadAll(const std::vector<std::filesystem::path>& dirs);

  /// The plugin files LoadAll could not load, with why ("<path>: <kind>: <detail>").
  const std::vector<std::string>& skipped() const { return skipped_; }
  /// The folders LoadAll searched, in order.
  const std::vector<std::filesystem::path>& searched() const { return searched_; }

  /// The schema of `type`, or null when unknown.
  const component::ComponentSchema* Find(std::string_view type) const;

  /// Every registered type, sorted by type name.
  std::vector<const component::ComponentSchema*> Schemas() const;

  /// The message types each loaded plugin registered (AMBIDEX_REGISTER_MESSAGES), by plugin
  /// name; known to framework/msgs/codec.hpp while this registry lives.
  std::map<std::string, std::vector<std::string>> MessageTypes() const;

  /// The file each loaded plugin came from, by plugin name.
  const std::map<std::string, std::filesystem::path>& plugins() const { return plugin_files_; }

  /// Constructs a component of `type` and sets its type_name().
  /// @throws ambidex::InputError if the type is unknown or has no factory; whatever the
  ///         component's constructor throws.
  std::unique_ptr<component::Component> Create(std::string_view type,
                                               const component::ComponentOptions& options) const;

 private:
  struct Entry {
    component::ComponentSchema schema;
    ComponentFactory factory = nullptr;
    std::shared_ptr<PluginLibrary> library;  // keeps the code of the factory loaded
    std::string origin;                      // "plugin 'x' (path)" or "registered by hand"
  };
  std::map<std::string, Entry, std::less<>> entries_;
  std::map<std::string, std::filesystem::path> plugin_files_;
  std::vector<std::shared_ptr<PluginLibrary>> libraries_;  // loaded until the registry goes
  std::vector<std::string> skipped_;
  std::vector<std::filesystem::path> searched_;
};

}  // namespace ambidex::plugin
