#pragma once
// Helpers shared by the graph tests: a registry of hand-made schemas (no plugin needed) and the
// line:col of a piece of text, computed from the text itself.
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "framework/runtime/graph/graph_model.hpp"
#include "framework/runtime/plugin/component_registry.hpp"

namespace ambidex::graph::testing {

inline component::PortSpec Port(std::string name, component::PortDirection dir, std::string type,
                                std::string topic,
                                component::Qos qos = component::Qos::Reliable()) {
  return component::PortSpec{std::move(name), dir, std::move(type), std::move(topic), qos};
}

/// test::Talker (rate_hz, label, gains, names, verbose, count; out), test::Listener (expected;
/// in), test::BestEffortTalker (out, best effort), test::PoseListener (in of another type),
/// test::LatchedListener (in, transient local).
inline void FillRegistry(plugin::ComponentRegistry& registry) {
  using component::ParamSpec;
  using component::ParamType;
  using component::PortDirection;
  const std::string counter = "ambidex::msgs::Counter";
  component::ComponentSchema talker;
  talker.type = "test::Talker";
  talker.params = {
      ParamSpec{"rate_hz", ParamType::kDouble, 10.0, 0.1, 1000.0, "rate", false},
      ParamSpec{"label", ParamType::kString, std::string("x"), {}, {}, "label", false},
      ParamSpec{"gains", ParamType::kDoubleList, std::vector<double>{}, -10.0, 10.0, "gains",
                false},
      ParamSpec{
          "names", ParamType::kStringList, std::vector<std::string>{}, {}, {}, "names", false},
      ParamSpec{"verbose", ParamType::kBool, false, {}, {}, "verbose", false},
      ParamSpec{"count", ParamType::kInt, std::int64_t{1}, 0.0, 100.0, "count", false}};
  talker.ports = {Port("out", PortDirection::kOutput, counter, "chatter")};
  registry.Add(talker);
  component::ComponentSchema listener;
  listener.type = "test::Listener";
  listener.params = {
      ParamSpec{"expected", ParamType::kInt, std::int64_t{0}, 0.0, 1e6, "expected", false}};
  listener.ports = {Port("in", PortDirection::kInput, counter, "chatter")};
  registry.Add(listener);
  component::ComponentSchema be;
  be.type = "test::BestEffortTalker";
  be.ports = {
      Port("out", PortDirection::kOutput, counter, "chatter", component::Qos::BestEffort())};
  registry.Add(be);
  component::ComponentSchema pose;
  pose.type = "test::PoseListener";
  pose.ports = {Port("in", PortDirection::kInput, "ambidex::msgs::Pose", "pose")};
  registry.Add(pose);
  component::ComponentSchema latched;
  latched.type = "test::LatchedListener";
  latched.ports = {
      Port("in", PortDirection::kInput, counter, "chatter", component::Qos::Latched())};
  registry.Add(latched);
}

/// "file:line:col" of the `nth` occurrence of `needle` in `text` (1-based line and column).
inline std::string Where(const std::string& file, std::string_view text, std::string_view needle,
                         int nth = 0) {
  std::size_t pos = text.find(needle);
  for (int i = 0; i < nth && pos != std::string_view::npos; ++i)
    pos = text.find(needle, pos + 1);
  if (pos == std::string_view::npos) return "needle not found: " + std::string(needle);
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < pos; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return fmt::format("{}:{}:{}", file, line, pos - line_start + 1);
}

/// The diagnostics whose location is `where` (to assert "this error, at this place").
inline std::vector<std::string> At(const std::vector<Diagnostic>& diagnostics,
                                   const std::string& where) {
  std::vector<std::string> out;
  for (const auto& d : diagnostics)
    if (d.location.ToString() == where) out.push_back(d.message);
  return out;
}

inline std::string All(const std::vector<Diagnostic>& diagnostics) {
  std::string out;
  for (const auto& d : diagnostics)
    out += d.ToString() + "\n";
  return out;
}

}  // namespace ambidex::graph::testing
