#include "framework/runtime/graph/graph_validator.hpp"

#include <map>

#include <fmt/format.h>

#include "framework/runtime/plugin/component_registry.hpp"

namespace ambidex::graph {

using component::ComponentSchema;
using component::ParamType;
using component::ParamValue;
using component::PortDirection;

ParamValue CoerceToSpec(const component::ParamSpec& spec, const ParamValue& value) {
  if (spec.type == ParamType::kDouble && std::holds_alternative<std::int64_t>(value)) {
    return static_cast<double>(std::get<std::int64_t>(value));
  }
  if (spec.type == ParamType::kStringList && std::holds_alternative<std::vector<double>>(value) &&
      std::get<std::vector<double>>(value).empty()) {
    return std::vector<std::string>{};
  }
  return value;
}

std::vector<Endpoint> ResolveEndpoints(const GraphModel& graph,
                                       const plugin::ComponentRegistry& registry) {
  std::vector<Endpoint> endpoints;
  for (const ComponentDecl* c : graph.AllComponents()) {
    const ComponentSchema* schema = registry.Find(c->type);
    if (schema == nullptr) continue;
    for (const auto& port : schema->ports) {
      Endpoint e{c, &port, port.topic, c->location};
      if (const auto it = c->remaps.find(port.name); it != c->remaps.end()) {
        e.topic = it->second.topic;
        e.location = it->second.location;
      }
      endpoints.push_back(std::move(e));
    }
  }
  return endpoints;
}

namespace {

std::string Known(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names)
    out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

std::string Describe(const Endpoint& e) {
  return fmt::format("{}.{} ({} {}, {}, {}, depth {})", e.component->name, e.port->name,
                     e.port->direction == PortDirection::kOutput ? "writes" : "reads",
                     e.port->type_name, component::ToString(e.port->qos.reliability),
                     component::ToString(e.port->qos.durability), e.port->qos.depth);
}

void CheckComponent(const ComponentDecl& c, const ComponentSchema& schema,
                    std::vector<Diagnostic>& out) {
  for (const auto& [name, setting] : c.parameters) {
    const component::ParamSpec* spec = schema.FindParam(name);
    if (spec == nullptr) {
      std::vector<std::string> names;
      for (const auto& p : schema.params)
        names.push_back(p.name);
      out.push_back({setting.key_location,
                     fmt::format("component '{}' ({}) has no parameter '{}' (parameters: {})",
                                 c.name, c.type, name, Known(names))});
      continue;
    }
    const std::string why = component::CheckGraphValue(*spec, CoerceToSpec(*spec, setting.value));
    if (!why.empty()) {
      out.push_back({setting.value_location,
                     fmt::format("parameter '{}' of component '{}': {}", name, c.name, why)});
    }
  }
  for (const component::ParamSpec& spec : schema.params) {
    if (spec.required && c.parameters.count(spec.name) == 0) {
      out.push_back({c.location, fmt::format("component '{}' ({}) needs parameter '{}' ({})",
                                             c.name, c.type, spec.name, spec.description)});
    }
  }
  for (const auto& [port, remap] : c.remaps) {
    if (schema.FindPort(port) == nullptr) {
      std::vector<std::string> names;
      for (const auto& p : schema.ports)
        names.push_back(p.name);
      out.push_back(
          {remap.location, fmt::format("component '{}' ({}) has no port '{}' to remap (ports: {})",
                                       c.name, c.type, port, Known(names))});
    }
  }
}

void CheckTopics(const std::vector<Endpoint>& endpoints, std::vector<Diagnostic>& out) {
  std::map<std::string, std::vector<const Endpoint*>> by_topic;
  std::vector<std::string> order;
  for (const auto& e : endpoints) {
    auto& list = by_topic[e.topic];
    if (list.empty()) order.push_back(e.topic);
    list.push_back(&e);
  }
  for (const auto& topic : order) {
    const auto& list = by_topic[topic];
    // Message type: every endpoint must use the type of the first one.
    const Endpoint* reference = list.front();
    for (const Endpoint* e : list) {
      if (e->port->type_name != reference->port->type_name) {
        out.push_back({e->location, fmt::format("topic '{}': message type mismatch: {} but {}",
                                                topic, Describe(*e), Describe(*reference))});
      }
    }
    // QoS: every writer/reader pair of the same type (request vs offered).
    for (const Endpoint* reader : list) {
      if (reader->port->direction != PortDirection::kInput) continue;
      for (const Endpoint* writer : list) {
        if (writer->port->direction != PortDirection::kOutput) continue;
        if (writer->port->type_name != reader->port->type_name) continue;
        const std::string why = component::CheckCompatible(writer->port->qos, reader->port->qos);
        if (!why.empty()) {
          out.push_back(
              {reader->location,
               fmt::format("topic '{}': incompatible QoS, {} would receive nothing from {}: {}",
                           topic, Describe(*reader), Describe(*writer), why)});
        }
      }
    }
  }
}

/// Why a type may be unknown: the plugins that were found but did not load come first (the
/// type is likely in one of them), else the folders that were searched.
std::string UnknownType(const std::string& type, const std::vector<std::string>& known,
                        const plugin::ComponentRegistry& registry) {
  std::string why;
  if (!registry.skipped().empty()) {
    why = fmt::format("{} plugin(s) on the search path did not load: {}", registry.skipped().size(),
                      fmt::join(registry.skipped(), "; "));
  } else if (!registry.searched().empty()) {
    std::vector<std::string> dirs;
    for (const auto& d : registry.searched())
      dirs.push_back(d.string());
    why = fmt::format("no plugin in {} provides it; is its folder on AMBIDEX_PLUGIN_PATH?",
                      fmt::join(dirs, ", "));
  } else {
    why = "is its plugin on AMBIDEX_PLUGIN_PATH?";
  }
  return fmt::format("unknown component type '{}' (known types: {}; {})", type, Known(known), why);
}

}  // namespace

std::vector<Diagnostic> ValidateGraph(const GraphModel& graph,
                                      const plugin::ComponentRegistry& registry) {
  std::vector<Diagnostic> out;
  std::map<std::string, const ProcessDecl*> processes;
  for (const auto& p : graph.processes) {
    if (p.name.empty()) continue;  // reported by the loader
    if (const auto [it, fresh] = processes.emplace(p.name, &p); !fresh) {
      out.push_back({p.location, fmt::format("duplicate process name '{}' (first at {})", p.name,
                                             it->second->location.ToString())});
    }
  }
  if (graph.processes.empty())
    out.push_back({SourceLocation{graph.file, 1, 1}, "the graph has no process"});
  std::map<std::string, const ComponentDecl*> names;
  std::vector<std::string> types;
  for (const auto* s : registry.Schemas())
    types.push_back(s->type);
  for (const ComponentDecl* c : graph.AllComponents()) {
    if (!c->name.empty()) {
      if (const auto [it, fresh] = names.emplace(c->name, c); !fresh) {
        out.push_back(
            {c->name_location, fmt::format("duplicate component name '{}' (first at {})", c->name,
                                           it->second->name_location.ToString())});
      }
    }
    if (c->type.empty()) continue;  // reported by the loader
    const ComponentSchema* schema = registry.Find(c->type);
    if (schema == nullptr) {
      out.push_back({c->type_location, UnknownType(c->type, types, registry)});
      continue;
    }
    CheckComponent(*c, *schema, out);
  }
  CheckTopics(ResolveEndpoints(graph, registry), out);
  return out;
}

}  // namespace ambidex::graph
