#pragma once
/// @file
/// Loads a graph file into the GraphModel: YAML (`.yaml`, `.yml`, yaml-cpp) or XML (`.xml`,
/// tinyxml2), one schema in two syntaxes (docs/graphs.md). The loaders substitute
/// `$(arg name)`, load `include`d files (of either syntax, relative to the including file, with
/// their own file name in locations) and merge their processes by name.
///
/// Loading does not stop at the first problem: every unknown key, missing field, bad value and
/// unknown argument is appended to `errors` with its file:line:col, so that one run of
/// `ambidex graph validate` lists them all. Only a syntax error stops the file it is in.
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "framework/runtime/graph/graph_model.hpp"

namespace ambidex::graph {

/// Argument values given by the caller (`--arg name=value`), by name.
using ArgumentValues = std::map<std::string, std::string>;

/// Loads `file`, choosing the syntax by extension; problems are appended to `errors`.
/// @param args overrides of the top-level file's declared arguments; an undeclared name is an
/// error.
GraphModel LoadGraph(const std::filesystem::path& file, const ArgumentValues& args,
                     std::vector<Diagnostic>& errors);

/// Loads YAML text; `file` names it in locations and is the base of relative includes.
GraphModel LoadYamlGraph(std::string_view text, const std::string& file, const ArgumentValues& args,
                         std::vector<Diagnostic>& errors);

/// Loads XML text; `file` names it in locations and is the base of relative includes.
GraphModel LoadXmlGraph(std::string_view text, const std::string& file, const ArgumentValues& args,
                        std::vector<Diagnostic>& errors);

/// Loads `file` and throws when anything is wrong.
/// @throws GraphError listing every diagnostic.
GraphModel LoadGraphOrThrow(const std::filesystem::path& file, const ArgumentValues& args);

/// Parses "name=value" (the `--arg` syntax) into `args`.
/// @throws InputError if there is no '=' or the name is empty.
void ParseArgumentAssignment(std::string_view assignment, ArgumentValues& args);

}  // namespace ambidex::graph
