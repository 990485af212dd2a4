#pragma once
/// @file
/// The checks of the robot files in YAML (*.eef.yaml): each error names the file, the line and
/// the column of the node at fault. Internal to the model library.
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "framework/common/error.hpp"

namespace ambidex::model::internal {

/// Reads one YAML file with file:line:col context for every error.
class YamlReader final {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& what) const {
    const YAML::Mark m = node.Mark();
    if (m.is_null()) throw InputError(fmt::format("{}: {}", source_, what));
    throw InputError(fmt::format("{}:{}:{}: {}", source_, m.line + 1, m.column + 1, what));
  }

  void ExpectMap(const YAML::Node& node, const std::string& what) const {
    if (!node.IsMap()) Fail(node, what + " must be a map");
  }

  void CheckKeys(const YAML::Node& map, const std::set<std::string>& allowed,
                 const std::string& where) const {
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) Fail(kv.first, where + ": a key must be a string");
      const std::string key = kv.first.as<std::string>();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed)
          list += (list.empty() ? "" : ", ") + a;
        Fail(kv.first,
             fmt::format("unknown key '{}' in {} (expected one of: {})", key, where, list));
      }
    }
  }

  YAML::Node Required(const YAML::Node& map, const std::string& key,
                      const std::string& where) const {
    const YAML::Node v = map[key];
    if (!v) Fail(map, fmt::format("{} is missing the key '{}'", where, key));
    return v;
  }

  std::string Scalar(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) Fail(node, what + " must be a string");
    return node.as<std::string>();
  }

  std::vector<std::string> List(const YAML::Node& node, const std::string& what) const {
    if (!node.IsSequence()) Fail(node, what + " must be a list");
    std::vector<std::string> out;
    for (const auto& item : node)
      out.push_back(Scalar(item, "each entry of " + what));
    return out;
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

/// The YAML document `text` of `source`, a map.
/// @throws InputError "source:line:col: YAML syntax error: ..." or when it is not a map.
YAML::Node LoadYamlMap(const std::string& text, const std::string& source, const char* what);

/// A finite number. @throws InputError naming `what` and the node's place otherwise.
double FiniteNumber(const YamlReader& r, const YAML::Node& node, const std::string& what);

}  // namespace ambidex::model::internal

namespace ambidex::model {
struct PlanarBase;
}  // namespace ambidex::model

namespace ambidex::model::internal {

/// The `platform:` block of an end-effector file (planar_base.hpp).
PlanarBase ParsePlanarBase(const YamlReader& r, const YAML::Node& node);

}  // namespace ambidex::model::internal
