#pragma once
/// @file
/// Validation of a loaded graph against the component schemas, in ONE pass that reports every
/// problem (file:line:col) instead of stopping at the first: unknown component type, unknown
/// parameter, parameter of the wrong type or out of range (CheckValue), unknown port in a remap,
/// duplicate component or process name, and the whole-graph topic check: all writers and readers
/// of a topic must agree on the message type, and every writer/reader pair must have compatible
/// QoS (CheckCompatible). A QoS mismatch is an error here because DDS would silently deliver
/// nothing.
#include <string>
#include <vector>

#include "framework/runtime/component/component_schema.hpp"
#include "framework/runtime/graph/graph_model.hpp"

namespace ambidex::plugin {
class ComponentRegistry;
}

namespace ambidex::graph {

/// One port of one component of the graph, on the topic it uses after remapping.
struct Endpoint {
  const ComponentDecl* component = nullptr;
  const component::PortSpec* port = nullptr;
  std::string topic;
  SourceLocation location;  ///< the remap if the port is remapped, else the component
};

/// Every port of every component whose type is known, in graph order.
std::vector<Endpoint> ResolveEndpoints(const GraphModel& graph,
                                       const plugin::ComponentRegistry& registry);

/// Returns every diagnostic (empty when the graph is valid). Components of an unknown type are
/// reported once and otherwise skipped.
std::vector<Diagnostic> ValidateGraph(const GraphModel& graph,
                                      const plugin::ComponentRegistry& registry);

/// The value `value` converted to the declared type where the graph syntax cannot say it: an
/// int for a double parameter, an empty list for a string list. Other values are unchanged.
component::ParamValue CoerceToSpec(const component::ParamSpec& spec,
                                   const component::ParamValue& value);

}  // namespace ambidex::graph
