#include "framework/runtime/graph/graph_builder.hpp"

#include <fmt/format.h>

#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/graph/graph_validator.hpp"
#include "framework/runtime/graph/topic_warnings.hpp"
#include "framework/runtime/plugin/component_registry.hpp"

namespace ambidex::graph {

CheckedGraph LoadAndValidate(const std::filesystem::path& file, const ArgumentValues& args,
                             const plugin::ComponentRegistry& registry) {
  CheckedGraph out;
  out.model = LoadGraph(file, args, out.errors);
  // A graph that did not load at all (unreadable, not YAML or XML) has only follow-on errors
  // ("the graph has no process"): its load errors are the whole story.
  if (!out.errors.empty() && out.model.processes.empty()) return out;
  for (auto& d : ValidateGraph(out.model, registry))
    out.errors.push_back(std::move(d));
  out.warnings = UnmatchedTopics(out.model, registry);
  return out;
}

component::ComponentOptions MakeOptions(const ComponentDecl& decl,
                                        const plugin::ComponentRegistry& registry,
                                        component::Runtime* runtime) {
  component::ComponentOptions options;
  options.name = decl.name;
  options.runtime = runtime;
  const component::ComponentSchema* schema = registry.Find(decl.type);
  for (const auto& [name, setting] : decl.parameters) {
    const component::ParamSpec* spec = schema ? schema->FindParam(name) : nullptr;
    options.parameters[name] = spec ? CoerceToSpec(*spec, setting.value) : setting.value;
  }
  for (const auto& [port, remap] : decl.remaps)
    options.remaps[port] = remap.topic;
  return options;
}

std::optional<transport::SecurityFiles> SecurityFilesOf(const GraphModel& graph,
                                                        const std::string& process) {
  if (graph.security.directory.empty()) return std::nullopt;
  const std::string identity = process.empty() ? transport::kWholeGraphIdentity : process;
  transport::SecurityFiles files = transport::SecurityFilesIn(graph.security.directory, identity);
  if (const std::string missing = transport::FirstMissingFile(files); !missing.empty()) {
    throw InputError(fmt::format(
        "{}: DDS Security: {} of identity '{}' is missing or unreadable (make the directory "
        "with: ambidex security init {} --graph {})",
        graph.security.location.ToString(), missing, identity, graph.security.directory,
        graph.file));
  }
  return files;
}

std::size_t AddComponents(const GraphModel& graph, const std::string& process,
                          const plugin::ComponentRegistry& registry, component::Runtime& runtime) {
  if (!process.empty() && graph.FindProcess(process) == nullptr) {
    std::string known;
    for (const auto& p : graph.processes)
      known += (known.empty() ? "" : ", ") + p.name;
    throw InputError(
        fmt::format("{}: no process '{}' (processes: {})", graph.file, process, known));
  }
  std::size_t added = 0;
  for (const auto& p : graph.processes) {
    if (!process.empty() && p.name != process) continue;
    for (const auto& c : p.components) {
      runtime.AddComponent(registry.Create(c.type, MakeOptions(c, registry, &runtime)));
      ++added;
    }
  }
  return added;
}

}  // namespace ambidex::graph
