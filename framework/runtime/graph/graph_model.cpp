#include "framework/runtime/graph/graph_model.hpp"

#include <fmt/format.h>

namespace ambidex::graph {

std::string SourceLocation::ToString() const {
  return fmt::format("{}:{}:{}", file, line, column);
}

std::string Diagnostic::ToString() const {
  return fmt::format("{}: {}: {}", location.ToString(), warning ? "warning" : "error", message);
}

namespace {
std::string JoinDiagnostics(const std::vector<Diagnostic>& diagnostics) {
  std::string out;
  for (const auto& d : diagnostics) {
    if (!out.empty()) out += '\n';
    out += d.ToString();
  }
  return out;
}
}  // namespace

GraphError::GraphError(std::vector<Diagnostic> diagnostics)
    : InputError(JoinDiagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}

const ProcessDecl* GraphModel::FindProcess(const std::string& name) const {
  for (const auto& p : processes)
    if (p.name == name) return &p;
  return nullptr;
}

std::vector<const ComponentDecl*> GraphModel::AllComponents() const {
  std::vector<const ComponentDecl*> out;
  for (const auto& p : processes)
    for (const auto& c : p.components)
      out.push_back(&c);
  return out;
}

const char* ToString(RestartPolicy policy) {
  return policy == RestartPolicy::kOnFailure ? "on-failure" : "never";
}

std::string Describe(const GraphModel& graph) {
  std::string out;
  if (!graph.security.directory.empty())
    out += fmt::format("security {}\n", graph.security.directory);
  for (const auto& e : graph.external)
    out += fmt::format("external {}\n", e.topic);
  for (const auto& a : graph.arguments) {
    out += fmt::format("arg {} default={}{} value={} description={}\n", a.name,
                       a.has_default ? "" : "(none)", a.default_value, a.value, a.description);
  }
  for (const auto& p : graph.processes) {
    out += fmt::format("process {} restart={} max_restarts={}\n", p.name, ToString(p.restart),
                       p.max_restarts);
    for (const auto& c : p.components) {
      out += fmt::format("  component {} type={}\n", c.name, c.type);
      for (const auto& [name, setting] : c.parameters) {
        out += fmt::format("    param {} {} = {}\n", name,
                           component::ToString(component::TypeOf(setting.value)),
                           component::ToString(setting.value));
      }
      for (const auto& [port, remap] : c.remaps)
        out += fmt::format("    remap {} -> {}\n", port, remap.topic);
    }
  }
  return out;
}

}  // namespace ambidex::graph
