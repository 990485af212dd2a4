#pragma once
/// @file
/// What the YAML and the XML loader share: the include stack and error sink, argument
/// resolution, `$(arg name)` substitution, and the typing of values (both syntaxes read a value's
/// text as a YAML flow value, so `10` is an int, `1.5` a double, `[1, 2]` a double list and
/// `'10'` a string in either file).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "framework/runtime/graph/graph_loader.hpp"

namespace ambidex::graph::internal {

struct Context {
  std::vector<Diagnostic>* errors = nullptr;
  std::vector<std::string> include_stack;  ///< canonical paths of the files being loaded

  void Error(const SourceLocation& at, std::string message) const {
    errors->push_back(Diagnostic{at, std::move(message)});
  }
};

/// Argument overrides with where each was given (the include element); missing = command line.
struct Overrides {
  ArgumentValues values;
  std::map<std::string, SourceLocation> locations;
};

/// The value ResolveArguments gives a required argument that has none (already reported), so
/// that its uses are skipped without a second error.
inline constexpr std::string_view kUnsetArgument = "\x01unset";

/// Sets each declaration's value (override, else default) and returns name -> value.
/// Errors: a required argument without a value; an override of an undeclared argument.
std::map<std::string, std::string> ResolveArguments(std::vector<ArgumentDecl>& decls,
                                                    const Overrides& overrides,
                                                    const std::string& file, const Context& ctx);

/// Replaces every `$(arg name)`, `$(env NAME)` and `$(env NAME DEFAULT)` in `text` (the
/// environment is read at load time); nullopt (and an error at `at`) for an unknown argument,
/// an unset environment variable without a default, or a malformed `$(...)`.
std::optional<std::string> Substitute(std::string_view text,
                                      const std::map<std::string, std::string>& args,
                                      const SourceLocation& at, const Context& ctx);

/// Types a YAML value node (scalar or sequence of scalars) as a ParamValue; nullopt and an
/// error for a map, a null, a list of bools or a mixed list. Plain scalars that contain
/// `$(arg ...)` are substituted and read again as YAML; quoted scalars stay strings.
std::optional<component::ParamValue> ToParamValue(const YAML::Node& node,
                                                  const std::map<std::string, std::string>& args,
                                                  const SourceLocation& at, const Context& ctx);

/// Types text given in an XML attribute: substituted, then read as a YAML flow value.
std::optional<component::ParamValue> TextToParamValue(
    std::string_view text, const std::map<std::string, std::string>& args, const SourceLocation& at,
    const Context& ctx);

std::optional<RestartPolicy> ParseRestartPolicy(std::string_view text);

/// Reports a process whose name is already used in the same file (an error), or merges it into
/// the process of that name that an include brought in.
void AddProcess(ProcessDecl process, GraphModel& model, const std::string& file,
                const Context& ctx);

/// Sets the graph's security directory from the text `directory` written at `at` (relative to
/// the graph file's folder; "" leaves security off), or reports a non-empty one in an included
/// file, where it has no meaning: security is the whole graph's.
void SetSecurity(const std::string& directory, const SourceLocation& at, GraphModel& model,
                 const Context& ctx);

/// Loads an included file (any syntax) and merges its processes into `into` by process name.
void LoadInclude(const std::string& including_file, const std::string& include_file,
                 const Overrides& overrides, const SourceLocation& at, GraphModel& into,
                 Context& ctx);

/// Loads by extension within a context (the include stack), or reports an unreadable file.
GraphModel LoadFileIn(const std::filesystem::path& file, const Overrides& overrides,
                      const SourceLocation& at, Context& ctx);

GraphModel LoadYamlIn(std::string_view text, const std::string& file, const Overrides& overrides,
                      Context& ctx);
GraphModel LoadXmlIn(std::string_view text, const std::string& file, const Overrides& overrides,
                     Context& ctx);

}  // namespace ambidex::graph::internal
