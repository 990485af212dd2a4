#include "framework/robotics/model/yaml_reader.hpp"

#include <cmath>

namespace ambidex::model::internal {

YAML::Node LoadYamlMap(const std::string& text, const std::string& source, const char* what) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}:{}:{}: YAML syntax error: {}", source, e.mark.line + 1,
                                 e.mark.column + 1, e.msg));
  }
  if (!root.IsMap()) throw InputError(fmt::format("{}: {} must be a YAML map", source, what));
  return root;
}

double FiniteNumber(const YamlReader& r, const YAML::Node& node, const std::string& what) {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value))
    r.Fail(node, what + " must be a number");
  if (!std::isfinite(value)) r.Fail(node, fmt::format("{} must be finite, got {}", what, value));
  return value;
}

}  // namespace ambidex::model::internal
