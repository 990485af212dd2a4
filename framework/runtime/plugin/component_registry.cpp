#include "framework/runtime/plugin/component_registry.hpp"

#include <exception>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/runtime/component/component.hpp"
#include "framework/runtime/plugin/plugin_library.hpp"
#include "framework/runtime/plugin/plugin_search.hpp"

namespace ambidex::plugin {

ComponentRegistry::ComponentRegistry() = default;
ComponentRegistry::~ComponentRegistry() = default;

void ComponentRegistry::Add(component::ComponentSchema schema, ComponentFactory factory) {
  if (const auto it = entries_.find(schema.type); it != entries_.end()) {
    throw PluginError(
        PluginErrorKind::kDuplicateType, schema.type,
        fmt::format("'{}' is registered twice: by {} and by hand", schema.type, it->second.origin));
  }
  std::string type = schema.type;
  entries_.emplace(std::move(type), Entry{std::move(schema), factory, nullptr, "hand"});
}

void ComponentRegistry::LoadPlugin(const std::filesystem::path& file) {
  const std::shared_ptr<PluginLibrary> library = PluginLibrary::Open(file);
  const ambidex_plugin_descriptor& d = library->descriptor();
  const std::string path = library->path().string();
  const std::string origin = fmt::format("plugin '{}' ({})", library->name(), path);
  std::map<std::string, Entry, std::less<>> loaded;
  for (std::uint32_t i = 0; i < d.num_types; ++i) {
    const ambidex_component_type& t = d.types[i];
    const std::string type = t.type ? t.type : "";
    if (type.empty() || t.factory == nullptr) {
      throw PluginError(PluginErrorKind::kNotAPlugin, path,
                        fmt::format("type #{} has no name or no factory", i));
    }
    if (const auto it = entries_.find(type); it != entries_.end()) {
      throw PluginError(PluginErrorKind::kDuplicateType, path,
                        fmt::format("component type '{}' is provided by both {} and {}", type,
                                    it->second.origin, origin));
    }
    if (loaded.count(type) != 0) {
      throw PluginError(PluginErrorKind::kDuplicateType, path,
                        fmt::format("component type '{}' is listed twice by {}", type, origin));
    }
    component::ComponentSchema schema;
    try {
      component::ComponentOptions options;
      options.name = "schema";
      options.runtime = nullptr;
      const std::unique_ptr<component::Component> probe = t.factory(options);
      if (!probe) throw std::runtime_error("the factory returned null");
      schema = probe->Schema();
    } catch (const std::exception& e) {
      throw PluginError(
          PluginErrorKind::kFactoryThrew, path,
          fmt::format("the factory of '{}' threw while reading its schema: {}", type, e.what()));
    } catch (...) {
      throw PluginError(
          PluginErrorKind::kFactoryThrew, path,
          fmt::format("the factory of '{}' threw a non-std exception while reading its schema",
                      type));
    }
    schema.type = type;
    schema.plugin = library->name();
    if (schema.description.empty() && t.description) schema.description = t.description;
    loaded.emplace(type, Entry{std::move(schema), t.factory, library, origin});
  }
  for (auto& [type, entry] : loaded)
    entries_.emplace(type, std::move(entry));
  plugin_files_[library->name()] = library->path();
  libraries_.push_back(library);  // a plugin of message types only has no entry to keep it
}

std::vector<PluginError> ComponentRegistry::LoadAll(
    const std::vector<std::filesystem::path>& dirs) {
  std::vector<PluginError> errors =
      LoadEachPlugin(dirs, [this](const std::filesystem::path& file) { LoadPlugin(file); });
  searched_.insert(searched_.end(), dirs.begin(), dirs.end());
  for (const PluginError& e : errors)
    skipped_.emplace_back(e.what());
  return errors;
}

std::map<std::string, std::vector<std::string>> ComponentRegistry::MessageTypes() const {
  std::map<std::string, std::vector<std::string>> out;
  for (const auto& library : libraries_) {
    const ambidex_messages_descriptor* messages = library->messages_descriptor();
    for (std::uint32_t i = 0; messages != nullptr && i < messages->num_types; ++i)
      out[library->name()].emplace_back(messages->types[i].type_name);
  }
  return out;
}

const component::ComponentSchema* ComponentRegistry::Find(std::string_view type) const {
  const auto it = entries_.find(type);
  return it == entries_.end() ? nullptr : &it->second.schema;
}

std::vector<const component::ComponentSchema*> ComponentRegistry::Schemas() const {
  std::vector<const component::ComponentSchema*> out;
  out.reserve(entries_.size());
  for (const auto& [type, entry] : entries_)
    out.push_back(&entry.schema);
  return out;
}

std::unique_ptr<component::Component> ComponentRegistry::Create(
    std::string_view type, const component::ComponentOptions& options) const {
  const auto it = entries_.find(type);
  if (it == entries_.end()) throw InputError(fmt::format("unknown component type '{}'", type));
  if (it->second.factory == nullptr) {
    throw InputError(fmt::format("component type '{}' has a schema but no factory", type));
  }
  std::unique_ptr<component::Component> c = it->second.factory(options);
  if (!c) throw Error(fmt::format("the factory of component type '{}' returned null", type));
  c->set_type_name(it->first);
  return c;
}

}  // namespace ambidex::plugin
