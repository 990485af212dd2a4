#pragma once
/// @file
/// From a validated graph to running components: what `ambidex run` (and the system-test
/// library) do between loading a graph and spinning the Runtime. Kept here rather than in the
/// tool so that tests and other front ends build graphs the same way.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "framework/runtime/component/component_options.hpp"
#include "framework/runtime/graph/graph_loader.hpp"
#include "framework/runtime/transport/security_files.hpp"

namespace ambidex::plugin {
class ComponentRegistry;
class PluginError;
}  // namespace ambidex::plugin

namespace ambidex::component {
class Runtime;
}

namespace ambidex::graph {

/// A loaded graph and every problem found loading it and validating it against `registry`.
struct CheckedGraph {
  GraphModel model;
  std::vector<Diagnostic> errors;  ///< load errors first, then validation errors
  /// Of a graph that loaded: its unmatched topics (topic_warnings.hpp).
  std::vector<Diagnostic> warnings = {};
};

/// Loads `file` with `args` and validates it (never throws for a bad graph; see errors).
CheckedGraph LoadAndValidate(const std::filesystem::path& file, const ArgumentValues& args,
                             const plugin::ComponentRegistry& registry);

/// The options a component of the graph is constructed with: its name, its parameters
/// converted to the declared types (CoerceToSpec) and its remaps.
/// @pre the graph validated (the type is in `registry`).
component::ComponentOptions MakeOptions(const ComponentDecl& decl,
                                        const plugin::ComponentRegistry& registry,
                                        component::Runtime* runtime);

/// The DDS Security files of graph process `process` (the whole graph's identity when empty), or
/// nullopt when the graph has no `security`.
/// @throws InputError at the graph's `security` setting when a file is missing, with the
/// `ambidex security init` command that makes it.
std::optional<transport::SecurityFiles> SecurityFilesOf(const GraphModel& graph,
                                                        const std::string& process);

/// Constructs the components of process `process` (every process when empty), in graph
/// order, and adds them to `runtime`. Returns how many were added.
/// @throws InputError for an unknown process name; whatever a component constructor throws.
std::size_t AddComponents(const GraphModel& graph, const std::string& process,
                          const plugin::ComponentRegistry& registry, component::Runtime& runtime);

}  // namespace ambidex::graph
