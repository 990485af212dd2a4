#pragma once
/// @file
/// The static description of a component type: what `ambidex plugins` lists and what the graph
/// validator checks against. It is extracted from a component's constructor (ports and
/// parameters are declared there), so schema and behaviour cannot drift apart.
#include <string>
#include <vector>

#include "framework/runtime/component/parameter.hpp"
#include "framework/runtime/component/port_spec.hpp"

namespace ambidex::component {

struct ComponentSchema {
  std::string type;  ///< "namespace::Name", e.g. "example::Talker"
  std::string description;
  std::string plugin;  ///< the plugin (shared library) that provides it; "" for built-ins
  std::vector<ParamSpec> params;
  std::vector<PortSpec> ports;

  const ParamSpec* FindParam(const std::string& name) const {
    for (const auto& p : params)
      if (p.name == name) return &p;
    return nullptr;
  }
  const PortSpec* FindPort(const std::string& name) const {
    for (const auto& p : ports)
      if (p.name == name) return &p;
    return nullptr;
  }
};

}  // namespace ambidex::component
