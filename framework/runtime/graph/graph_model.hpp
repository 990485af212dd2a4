#pragma once
/// @file
/// The one model of a component graph, whatever file format it came from (docs/graphs.md):
/// arguments with defaults, processes, and in each process the components with their type,
/// name, parameter values and topic remaps. Every element remembers where it was written
/// (file:line:col) so that validation errors point at the text, including errors inside an
/// included file. The loaders (graph_loader.hpp) resolve `$(arg ...)` and `include`, so the
/// model is the flat, substituted graph that runs.
#include <map>
#include <string>
#include <vector>

#include "framework/common/error.hpp"
#include "framework/runtime/component/parameter.hpp"

namespace ambidex::graph {

/// A position in a graph file; line and column are 1-based (column 1 when unknown).
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;

  /// "file:line:col".
  std::string ToString() const;
};

/// One error (or warning) found while loading or validating a graph.
struct Diagnostic {
  SourceLocation location;
  std::string message;
  /// A warning does not make the graph invalid (e.g. a topic no component of the graph writes).
  bool warning = false;

  /// "file:line:col: error: message" ("warning: " for a warning).
  std::string ToString() const;
};

/// Thrown when a graph does not load or does not validate; carries every diagnostic and its
/// what() lists them one per line. An InputError: `ambidex` exits with code 2.
class GraphError final : public InputError {
 public:
  explicit GraphError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// A declared argument: `$(arg name)` expands to the value given on the command line
/// (`--arg name=value`) or else to the default; an argument without a default is required.
struct ArgumentDecl {
  std::string name;
  bool has_default = false;
  std::string default_value;
  std::string description;
  std::string value;  ///< the value used for substitution (override or default)
  SourceLocation location;
};

struct ParameterSetting {
  component::ParamValue value;
  SourceLocation key_location;    ///< where the parameter's name is written
  SourceLocation value_location;  ///< where its value is written
};

struct RemapSetting {
  std::string topic;
  SourceLocation location;  ///< where the port name of the remap is written
};

struct ComponentDecl {
  std::string type;  ///< "namespace::Name", looked up in the ComponentRegistry
  std::string name;  ///< instance name, unique in the graph
  std::map<std::string, ParameterSetting> parameters;
  std::map<std::string, RemapSetting> remaps;  ///< port name -> topic
  SourceLocation location;
  SourceLocation type_location;
  SourceLocation name_location;
};

enum class RestartPolicy { kNever, kOnFailure };

/// One OS process under `ambidex launch`; `ambidex run` runs one or all of them in-process.
struct ProcessDecl {
  std::string name;
  RestartPolicy restart = RestartPolicy::kNever;
  int max_restarts = 3;  ///< with kOnFailure: restarts before launch gives up on the process
  std::vector<ComponentDecl> components;  ///< in file order: configured/activated in this order
  SourceLocation location;
};

/// DDS Security for every process of the graph (docs/security.md): the directory that
/// `ambidex security init` wrote, resolved against the graph file's folder; empty: none.
struct SecuritySetting {
  std::string directory;
  SourceLocation location;  ///< where it is written
};

/// A topic that something outside the graph writes or reads (another graph, a tool, a test): the
/// validator does not warn that it has readers but no writer in the graph, or the other way round.
struct ExternalTopic {
  std::string topic;
  SourceLocation location;
};

struct GraphModel {
  std::string file;                     ///< the top-level file
  SecuritySetting security;             ///< of the top-level file
  std::vector<ArgumentDecl> arguments;  ///< of the top-level file
  std::vector<ProcessDecl> processes;   ///< in file order, includes merged in by process name
  std::vector<ExternalTopic> external;  ///< of every file, included ones too

  /// The process named `name`, or null.
  const ProcessDecl* FindProcess(const std::string& name) const;
  /// Every component of every process, in order.
  std::vector<const ComponentDecl*> AllComponents() const;
};

/// A canonical text of the model's content without source locations: two graphs that mean the
/// same (a YAML file and its XML twin) have the same description.
std::string Describe(const GraphModel& graph);

const char* ToString(RestartPolicy policy);

}  // namespace ambidex::graph
