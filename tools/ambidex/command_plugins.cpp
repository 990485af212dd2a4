/// `ambidex plugins [--json]`: loads every plugin on the search path (AMBIDEX_PLUGIN_PATH, then
/// the install directory) and lists the component types with their parameters and ports, and
/// the planner types of the plugins that export `ambidex_planners_v2` (planner_abi.hpp).
/// Plugins that fail to load are reported with their classified error; exit 1 if any failed.
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framework/runtime/plugin/component_registry.hpp"
#include "framework/runtime/plugin/planner_registry.hpp"
#include "framework/runtime/plugin/plugin_search.hpp"
#include "plugins/planners/planner.hpp"  // the planner layout fingerprint PlannerRegistry checks
#include "tools/ambidex/command.hpp"

namespace ambidex::tools {
namespace {

using component::ParamSpec;
using component::PortDirection;
using component::PortSpec;

nlohmann::json ValueJson(const component::ParamValue& v) {
  return std::visit([](const auto& x) { return nlohmann::json(x); }, v);
}

std::string Range(const ParamSpec& p) {
  if (!p.min && !p.max) return "";
  return fmt::format(" in {}{}, {}{}", p.min_exclusive ? "(" : "[",
                     p.min ? fmt::format("{}", *p.min) : "-inf",
                     p.max ? fmt::format("{}", *p.max) : "inf", p.max_exclusive ? ")" : "]");
}

int RunPlugins(bool json) {
  plugin::ComponentRegistry registry;
  const auto dirs = plugin::PluginSearchPath();
  auto errors = registry.LoadAll(dirs);
  plugin::PlannerRegistry planners;
  // A file that failed for the component loader fails here the same way: report it once.
  for (auto& e : planners.LoadAll(dirs)) {
    bool seen = false;
    for (const auto& known : errors)
      seen = seen || std::string(known.what()) == e.what();
    if (!seen) errors.push_back(std::move(e));
  }
  if (json) {
    nlohmann::json out;
    out["search_path"] = nlohmann::json::array();
    for (const auto& d : dirs)
      out["search_path"].push_back(d.string());
    out["plugins"] = nlohmann::json::array();
    const auto messages = registry.MessageTypes();
    for (const auto& [name, file] : registry.plugins()) {
      const auto it = messages.find(name);
      out["plugins"].push_back(
          {{"name", name},
           {"file", file.string()},
           {"messages", it == messages.end() ? std::vector<std::string>{} : it->second}});
    }
    out["components"] = nlohmann::json::array();
    for (const auto* s : registry.Schemas()) {
      nlohmann::json c{{"type", s->type}, {"plugin", s->plugin}, {"description", s->description}};
      c["params"] = nlohmann::json::array();
      for (const auto& p : s->params) {
        nlohmann::json j{{"name", p.name},
                         {"type", component::ToString(p.type)},
                         {"default", ValueJson(p.default_value)},
                         {"description", p.description},
                         {"read_only", p.read_only}};
        j["min"] = p.min ? nlohmann::json(*p.min) : nlohmann::json(nullptr);
        j["max"] = p.max ? nlohmann::json(*p.max) : nlohmann::json(nullptr);
        j["min_exclusive"] = p.min_exclusive;
        j["max_exclusive"] = p.max_exclusive;
        c["params"].push_back(j);
      }
      c["ports"] = nlohmann::json::array();
      for (const auto& p : s->ports) {
        c["ports"].push_back(
            {{"name", p.name},
             {"direction", p.direction == PortDirection::kOutput ? "output" : "input"},
             {"type", p.type_name},
             {"topic", p.topic},
             {"reliability", component::ToString(p.qos.reliability)},
             {"durability", component::ToString(p.qos.durability)},
             {"depth", p.qos.depth}});
      }
      out["components"].push_back(c);
    }
    out["planners"] = nlohmann::json::array();
    for (const auto& p : planners.List()) {
      out["planners"].push_back({{"name", p.name},
                                 {"description", p.description},
                                 {"plugin", p.plugin},
                                 {"file", p.file.string()}});
    }
    out["errors"] = nlohmann::json::array();
    for (const auto& e : errors) {
      out["errors"].push_back(
          {{"kind", plugin::ToString(e.kind())}, {"path", e.path()}, {"message", e.what()}});
    }
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    for (const auto* s : registry.Schemas()) {
      std::printf("%s  (plugin %s)\n", s->type.c_str(), s->plugin.c_str());
      if (!s->description.empty()) std::printf("  %s\n", s->description.c_str());
      for (const auto& p : s->params) {
        std::printf("  param %s: %s = %s%s%s  %s\n", p.name.c_str(), component::ToString(p.type),
                    component::ToString(p.default_value).c_str(), Range(p).c_str(),
                    p.read_only ? " (read-only)" : "", p.description.c_str());
      }
      for (const auto& p : s->ports) {
        std::printf("  %s %s: %s on \"%s\" (%s, %s, depth %d)\n",
                    p.direction == PortDirection::kOutput ? "output" : "input ", p.name.c_str(),
                    p.type_name.c_str(), p.topic.c_str(), component::ToString(p.qos.reliability),
                    component::ToString(p.qos.durability), p.qos.depth);
      }
    }
    for (const auto& [plugin_name, types] : registry.MessageTypes())
      for (const auto& type : types)
        std::printf("message %s  (plugin %s)\n", type.c_str(), plugin_name.c_str());
    for (const auto& p : planners.List()) {
      std::printf("planner %s  (plugin %s)\n", p.name.c_str(), p.plugin.c_str());
      if (!p.description.empty()) std::printf("  %s\n", p.description.c_str());
    }
    if (registry.Schemas().empty()) {
      std::string path;
      for (const auto& d : dirs)
        path += (path.empty() ? "" : ":") + d.string();
      std::printf("no component types found on the plugin search path %s\n", path.c_str());
    }
    for (const auto& e : errors)
      std::fprintf(stderr, "error: %s\n", e.what());
  }
  return errors.empty() ? kExitOk : kExitFailed;
}

void Setup(CLI::App& root, int& exit_code) {
  CLI::App* cmd = root.add_subcommand("plugins",
                                      "List the component types of the plugins found "
                                      "(AMBIDEX_PLUGIN_PATH, then the install directory), "
                                      "with parameters and ports, and their planners");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "print JSON on stdout");
  cmd->callback([json, &exit_code] { exit_code = RunPlugins(*json); });
}

}  // namespace
}  // namespace ambidex::tools

AMBIDEX_COMMAND(plugins, ambidex::tools::Setup);
