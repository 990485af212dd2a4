#include "framework/runtime/plugin/planner_registry.hpp"

#include <utility>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/runtime/plugin/plugin_library.hpp"
#include "framework/runtime/plugin/plugin_search.hpp"

namespace ambidex::plugin {
namespace {

std::string OriginOf(const PlannerInfo& info) {
  return info.plugin.empty() && info.file.empty()
             ? std::string("registered by hand")
             : fmt::format("plugin '{}' ({})", info.plugin, info.file.string());
}

}  // namespace

PlannerRegistry::PlannerRegistry(std::uint64_t planner_layout_fingerprint)
    : planner_layout_fingerprint_(planner_layout_fingerprint) {}
PlannerRegistry::~PlannerRegistry() = default;

void PlannerRegistry::Add(std::string name, std::string description, PlannerFactory factory) {
  if (name.empty()) throw InputError("planner registry: empty planner name");
  if (factory == nullptr) throw InputError(fmt::format("planner '{}': no factory", name));
  if (const auto it = entries_.find(name); it != entries_.end()) {
    throw PluginError(
        PluginErrorKind::kDuplicateType, name,
        fmt::format("planner '{}' is registered already by {}", name, OriginOf(it->second.info)));
  }
  Entry e;
  e.info = PlannerInfo{name, std::move(description), "", {}};
  e.factory = factory;
  entries_.emplace(std::move(name), std::move(e));
}

void PlannerRegistry::LoadPlugin(const std::filesystem::path& file) {
  std::shared_ptr<PluginLibrary> library = PluginLibrary::Open(file);
  const ambidex_planner_descriptor* d = library->planner_descriptor();
  if (d == nullptr) return;
  if (d->layout_fingerprint != planner_layout_fingerprint_) {
    throw PluginError(
        PluginErrorKind::kAbiMismatch, file.string(),
        FingerprintMessage("planner", d->layout_fingerprint, planner_layout_fingerprint_,
                           kPlannerAbiVersion, "plugins/planners/planner.hpp (kPlannerLayout)"));
  }
  std::vector<Entry> loaded;
  for (std::uint32_t i = 0; i < d->num_planners; ++i) {
    const ambidex_planner_type& t = d->planners[i];
    if (t.name == nullptr || *t.name == '\0' || t.factory == nullptr) {
      throw PluginError(PluginErrorKind::kNotAPlugin, file.string(),
                        fmt::format("planner entry {} has no name or no factory", i));
    }
    Entry e;
    e.info = PlannerInfo{t.name, t.description ? t.description : "", library->name(), file};
    e.factory = t.factory;
    e.library = library;
    const auto clash = entries_.find(e.info.name);
    bool twice = false;
    for (const Entry& other : loaded)
      twice = twice || other.info.name == e.info.name;
    if (clash != entries_.end() || twice) {
      throw PluginError(
          PluginErrorKind::kDuplicateType, file.string(),
          fmt::format("planner '{}' is provided by {} and by plugin '{}' ({})", e.info.name,
                      clash != entries_.end() ? OriginOf(clash->second.info) : "this plugin",
                      e.info.plugin, file.string()));
    }
    loaded.push_back(std::move(e));
  }
  for (Entry& e : loaded) {
    std::string name = e.info.name;
    entries_.emplace(std::move(name), std::move(e));
  }
}

std::vector<PluginError> PlannerRegistry::LoadAll(const std::vector<std::filesystem::path>& dirs) {
  return LoadEachPlugin(dirs, [this](const std::filesystem::path& file) { LoadPlugin(file); });
}

const PlannerInfo* PlannerRegistry::Find(std::string_view name) const {
  const auto it = entries_.find(name);
  return it == entries_.end() ? nullptr : &it->second.info;
}

std::vector<PlannerInfo> PlannerRegistry::List() const {
  std::vector<PlannerInfo> out;
  for (const auto& [name, e] : entries_)
    out.push_back(e.info);
  return out;
}

PlannerFactory PlannerRegistry::Factory(std::string_view name) const {
  const auto it = entries_.find(name);
  if (it == entries_.end()) {
    std::string known;
    for (const auto& [n, e] : entries_)
      known += (known.empty() ? "" : ", ") + n;
    throw InputError(fmt::format("unknown planner '{}' (known: {})", name,
                                 known.empty() ? "none found on the plugin search path" : known));
  }
  return it->second.factory;
}

}  // namespace ambidex::plugin
