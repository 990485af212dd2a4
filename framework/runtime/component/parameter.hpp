#pragma once
/// @file
/// Declared parameters of a component: a typed value with a default, an optional range, a
/// description and a read-only flag (after ROS 2's ParameterDescriptor and OMPL's declareParam).
/// Graph validation checks the values a graph sets against these specs before anything runs.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace ambidex::component {

enum class ParamType { kBool, kInt, kDouble, kString, kDoubleList, kStringList };

/// The value of a parameter. Integers are 64-bit; lists are homogeneous.
using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>,
                                std::vector<std::string>>;

/// The name of a type as graphs and `ambidex plugins` spell it: bool, int, double, string,
/// double[], string[].
const char* ToString(ParamType type);

/// The type held by a value.
ParamType TypeOf(const ParamValue& value);

/// Formats a value for messages and `ambidex plugins` ("1.5", "[1, 2]", "\"text\"").
std::string ToString(const ParamValue& value);

/// What a component declares about one parameter.
struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kDouble;
  ParamValue default_value = 0.0;
  /// Inclusive bounds for int and double parameters (and every element of a double list).
  std::optional<double> min;
  std::optional<double> max;
  std::string description;
  /// Read-only parameters are set once from the graph and cannot change at run time.
  bool read_only = false;
  /// Make min / max exclusive, e.g. a rate in (0, 10000].
  bool min_exclusive = false;
  bool max_exclusive = false;
  /// A string or list parameter the graph must set, to a non-empty value (e.g. a component's
  /// scene file): graph validation refuses a graph that leaves it out or empty, naming the
  /// component, the parameter and the file:line, before anything runs.
  bool required = false;
};

/// A read-only double parameter with a lower bound (exclusive when `min_exclusive`) and an
/// optional upper bound: the common case of a component's tuning values.
inline ParamSpec ReadOnlyNumber(std::string name, double value, std::string description, double min,
                                bool min_exclusive, std::optional<double> max = std::nullopt) {
  ParamSpec p;
  p.name = std::move(name);
  p.type = ParamType::kDouble;
  p.default_value = value;
  p.min = min;
  p.min_exclusive = min_exclusive;
  p.max = max;
  p.description = std::move(description);
  p.read_only = true;
  return p;
}

/// A read-only integer parameter in [min, max] (max: none when not given), e.g. a count.
inline ParamSpec ReadOnlyInteger(std::string name, std::int64_t value, std::string description,
                                 std::int64_t min, std::optional<std::int64_t> max = std::nullopt) {
  ParamSpec p;
  p.name = std::move(name);
  p.type = ParamType::kInt;
  p.default_value = value;
  p.min = static_cast<double>(min);
  if (max) p.max = static_cast<double>(*max);
  p.description = std::move(description);
  p.read_only = true;
  return p;
}

/// A read-only string parameter the graph must set to a non-empty value (`required`).
inline ParamSpec RequiredString(std::string name, std::string description) {
  ParamSpec p;
  p.name = std::move(name);
  p.type = ParamType::kString;
  p.default_value = std::string();
  p.description = std::move(description);
  p.read_only = true;
  p.required = true;
  return p;
}

/// Returns an empty string when `value` satisfies `spec` (type, then range), else the reason,
/// e.g. "expected double, got string" or "3.5 is outside [0, 1]" ("(0, 1]" with an exclusive min).
/// An int value is accepted for a double parameter.
std::string CheckValue(const ParamSpec& spec, const ParamValue& value);

/// CheckValue for a value a graph sets: also "is required and must not be empty (<description>)"
/// for an empty value of a `required` parameter (whose default is empty: not a value to check).
std::string CheckGraphValue(const ParamSpec& spec, const ParamValue& value);

}  // namespace ambidex::component
