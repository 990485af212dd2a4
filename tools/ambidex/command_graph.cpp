/// `ambidex graph validate GRAPH [--arg NAME=VALUE]... [--json]`: loads a graph (YAML or XML),
/// loads the plugins on the search path and checks the graph against their schemas in one pass.
/// Every error is printed as `file:line:col: error: message` (stderr; a JSON list on stdout with
/// --json). Exit 0 when valid, 2 on any error.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "framework/runtime/graph/graph_builder.hpp"
#include "framework/runtime/plugin/component_registry.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/ambidex/graph_loading.hpp"

namespace ambidex::tools {
namespace {

struct ValidateOptions {
  std::string file;
  std::vector<std::string> args;
  bool json = false;
};

int RunValidate(const ValidateOptions& o) {
  plugin::ComponentRegistry registry;
  const graph::CheckedGraph g = LoadGraphWithPlugins(o.file, o.args, registry);
  std::size_t components = 0;
  for (const auto& p : g.model.processes)
    components += p.components.size();
  if (o.json) {
    const auto list = [](const std::vector<graph::Diagnostic>& diagnostics) {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& d : diagnostics) {
        out.push_back({{"file", d.location.file},
                       {"line", d.location.line},
                       {"column", d.location.column},
                       {"message", d.message}});
      }
      return out;
    };
    nlohmann::json out{{"file", o.file},
                       {"valid", g.errors.empty()},
                       {"processes", g.model.processes.size()},
                       {"components", components},
                       {"errors", list(g.errors)},
                       {"warnings", list(g.warnings)}};
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    for (const auto& d : g.errors)
      std::fprintf(stderr, "%s\n", d.ToString().c_str());
    for (const auto& d : g.warnings)
      std::fprintf(stderr, "%s\n", d.ToString().c_str());
    if (g.errors.empty()) {
      std::printf("%s: valid (%zu processes, %zu components)\n", o.file.c_str(),
                  g.model.processes.size(), components);
    } else {
      std::fprintf(stderr, "%s: %zu error%s\n", o.file.c_str(), g.errors.size(),
                   g.errors.size() == 1 ? "" : "s");
    }
  }
  return g.errors.empty() ? kExitOk : kExitBadInput;
}

void Setup(CLI::App& root, int& exit_code) {
  CLI::App* graph = root.add_subcommand("graph", "Work with graph files (validate)");
  graph->require_subcommand(1);
  CLI::App* validate = graph->add_subcommand(
      "validate",
      "Load a graph (YAML or XML) and check it against the component schemas of the plugins found; "
      "prints every error as file:line:col, exits 2 on any");
  auto o = std::make_shared<ValidateOptions>();
  validate->add_option("GRAPH", o->file, "the graph file (.yaml, .yml or .xml)")->required();
  validate->add_option("--arg", o->args, "NAME=VALUE: set a graph argument (repeatable)")
      ->allow_extra_args(false);
  validate->add_flag("--json", o->json, "print the result as JSON on stdout");
  validate->callback([o, &exit_code] { exit_code = RunValidate(*o); });
}

}  // namespace
}  // namespace ambidex::tools

AMBIDEX_COMMAND(graph, ambidex::tools::Setup);
