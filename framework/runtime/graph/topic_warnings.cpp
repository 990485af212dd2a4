#include "framework/runtime/graph/topic_warnings.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/graph/graph_validator.hpp"

namespace ambidex::graph {
namespace {

using component::PortDirection;

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

/// "; did you mean 'X'?" for the closest of `candidates` (the unmatched topics of the other
/// direction) within an edit per eight characters: a misspelled remap, not a sibling topic.
std::string Suggestion(const std::string& topic, const std::set<std::string>& candidates) {
  const std::string* best = nullptr;
  std::size_t best_distance = std::max<std::size_t>(1, topic.size() / 8) + 1;
  for (const std::string& c : candidates) {
    const std::size_t d = EditDistance(topic, c);
    if (d < best_distance) {
      best_distance = d;
      best = &c;
    }
  }
  return best ? fmt::format("; did you mean '{}'?", *best) : std::string();
}

/// True when the component reads the runtime's clock topic (its use_sim_time is set).
bool ReadsTheClock(const ComponentDecl& c) {
  const auto it = c.parameters.find("use_sim_time");
  return it != c.parameters.end() && component::ToString(it->second.value) == "true";
}

struct TopicUse {
  std::vector<const Endpoint*> writers, readers;
};

}  // namespace

std::vector<Diagnostic> UnmatchedTopics(const GraphModel& graph,
                                        const plugin::ComponentRegistry& registry) {
  const std::vector<Endpoint> endpoints = ResolveEndpoints(graph, registry);
  std::map<std::string, TopicUse> uses;
  std::vector<std::string> order;
  for (const Endpoint& e : endpoints) {
    auto [it, fresh] = uses.try_emplace(e.topic);
    if (fresh) order.push_back(e.topic);
    const bool output = e.port->direction == PortDirection::kOutput;
    (output ? it->second.writers : it->second.readers).push_back(&e);
  }
  std::set<std::string> external;
  for (const ExternalTopic& t : graph.external)
    external.insert(t.topic);
  // The runtime of a component on simulated time reads the clock (RuntimeOptions::clock_topic).
  for (const ComponentDecl* c : graph.AllComponents())
    if (ReadsTheClock(*c)) external.insert(component::RuntimeOptions{}.clock_topic);

  std::set<std::string> only_written, only_read;
  for (const auto& [topic, use] : uses) {
    if (external.count(topic) != 0) continue;
    if (use.readers.empty()) only_written.insert(topic);
    if (use.writers.empty()) only_read.insert(topic);
  }
  std::vector<Diagnostic> out;
  for (const std::string& topic : order) {
    if (external.count(topic) != 0) continue;
    const TopicUse& use = uses[topic];
    if (!use.writers.empty() && !use.readers.empty()) continue;
    const bool unread = use.readers.empty();
    const auto& ends = unread ? use.writers : use.readers;
    std::vector<std::string> names;
    for (const Endpoint* e : ends)
      names.push_back(fmt::format("{}.{}", e->component->name, e->port->name));
    out.push_back(
        {ends.front()->location,
         fmt::format("topic '{}' is {} {} but {} by no component of the graph{} (list it under "
                     "'external' if something outside the graph {} it)",
                     topic, unread ? "written by" : "read by", fmt::join(names, ", "),
                     unread ? "read" : "written",
                     Suggestion(topic, unread ? only_read : only_written),
                     unread ? "reads" : "writes"),
         true});
  }
  return out;
}

}  // namespace ambidex::graph
