#pragma once
/// @file
/// What a component is constructed from: its instance name, the parameter values and topic remaps
/// the graph gives it, and the runtime it lives in. Constructing a component never touches DDS
/// (ports and parameters are only declared), so the plugin loader can construct one with
/// `runtime == nullptr` to read its schema.
#include <map>
#include <string>

#include "framework/runtime/component/parameter.hpp"

namespace ambidex::component {

class Runtime;  // framework/runtime/executor: owns the DDS participant, the executor and the clock

struct ComponentOptions {
  std::string name;                              ///< instance name, unique in the graph
  std::map<std::string, ParamValue> parameters;  ///< overrides of declared defaults
  std::map<std::string, std::string> remaps;     ///< port name -> topic
  Runtime* runtime = nullptr;                    ///< null while only the schema is read
};

}  // namespace ambidex::component
