#pragma once
/// @file
/// What the commands that take a GRAPH (run, launch, graph validate, record --graph, security
/// init) do first: read the `--arg NAME=VALUE` options, load the plugins on the search path (a
/// plugin that does not load is a warning, not an error), and load and validate the graph.
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "framework/runtime/graph/graph_builder.hpp"
#include "framework/runtime/plugin/component_registry.hpp"
#include "framework/runtime/plugin/plugin_search.hpp"

namespace ambidex::tools {

/// The graph `file` with the `--arg` assignments `args`, checked against the plugins, which are
/// loaded into `registry` (it must outlive whatever runs the graph's components). Never throws
/// for a graph error: they are in the result's `errors`.
/// @throws InputError for a malformed assignment.
inline graph::CheckedGraph LoadGraphWithPlugins(const std::string& file,
                                                const std::vector<std::string>& args,
                                                plugin::ComponentRegistry& registry) {
  graph::ArgumentValues values;
  for (const auto& a : args)
    graph::ParseArgumentAssignment(a, values);
  for (const auto& e : registry.LoadAll(plugin::PluginSearchPath()))
    spdlog::warn("plugin skipped: {}", e.what());
  return graph::LoadAndValidate(file, values, registry);
}

/// The same, throwing every error at once; the warnings of a valid graph are logged when
/// `log_warnings` (not by each process launch starts: launch has logged them once).
/// @throws graph::GraphError when the graph does not load or validate.
inline graph::CheckedGraph LoadValidGraph(const std::string& file,
                                          const std::vector<std::string>& args,
                                          plugin::ComponentRegistry& registry,
                                          bool log_warnings = true) {
  graph::CheckedGraph g = LoadGraphWithPlugins(file, args, registry);
  if (!g.errors.empty()) throw graph::GraphError(std::move(g.errors));
  for (const graph::Diagnostic& w : g.warnings)
    if (log_warnings) spdlog::warn("{}", w.ToString());
  return g;
}

}  // namespace ambidex::tools
