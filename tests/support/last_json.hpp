#pragma once
/// @file
/// The last JSON object line of a tool's output: `ambidex ... --json` prints one JSON object on
/// stdout, and tests that merge stderr for diagnostics need to find it among the log lines.
#include <exception>
#include <optional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace ambidex::test_support {

/// The last line of `out` that starts with '{' and parses as JSON, or nullopt.
inline std::optional<nlohmann::json> LastJson(const std::string& out) {
  std::istringstream in(out);
  std::string line;
  std::optional<nlohmann::json> found;
  while (std::getline(in, line)) {
    if (line.empty() || line.front() != '{') continue;
    try {
      found = nlohmann::json::parse(line);
    } catch (const std::exception&) {
    }
  }
  return found;
}

}  // namespace ambidex::test_support
