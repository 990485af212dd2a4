#pragma once
/// @file
/// The warnings of a graph that is valid but probably not what was meant: a topic that
/// components of the graph read but none writes (a misspelled remap, a forgotten component), or
/// one that they write but none reads. A topic listed under the graph's `external` is exempt: a
/// tool, a test or another graph writes or reads it. The warning names the endpoints and, when a
/// topic of the other direction is spelled almost alike, suggests it.
#include <vector>

#include "framework/runtime/graph/graph_model.hpp"

namespace ambidex::plugin {
class ComponentRegistry;
}

namespace ambidex::graph {

/// The unmatched-topic warnings (Diagnostic::warning set), in graph order; components of an
/// unknown type are left out (the validator reports them).
std::vector<Diagnostic> UnmatchedTopics(const GraphModel& graph,
                                        const plugin::ComponentRegistry& registry);

}  // namespace ambidex::graph
