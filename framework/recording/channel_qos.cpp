#include "framework/recording/channel_qos.hpp"

#include <charconv>

#include <fmt/format.h>

#include "framework/common/error.hpp"

namespace ambidex::recording {

std::map<std::string, std::string> ChannelMetadata(const component::Qos& qos) {
  return {
      {"reliability",
       qos.reliability == component::Reliability::kReliable ? "reliable" : "best_effort"},
      {"durability",
       qos.durability == component::Durability::kTransientLocal ? "transient_local" : "volatile"},
      {"history_depth", std::to_string(qos.depth)},
  };
}

component::Qos ChannelQos(const std::map<std::string, std::string>& metadata) {
  component::Qos qos;
  if (const auto it = metadata.find("reliability"); it != metadata.end()) {
    if (it->second == "reliable")
      qos.reliability = component::Reliability::kReliable;
    else if (it->second == "best_effort")
      qos.reliability = component::Reliability::kBestEffort;
    else
      throw InputError(fmt::format("channel metadata reliability: unknown value '{}'", it->second));
  }
  if (const auto it = metadata.find("durability"); it != metadata.end()) {
    if (it->second == "volatile")
      qos.durability = component::Durability::kVolatile;
    else if (it->second == "transient_local")
      qos.durability = component::Durability::kTransientLocal;
    else
      throw InputError(fmt::format("channel metadata durability: unknown value '{}'", it->second));
  }
  if (const auto it = metadata.find("history_depth"); it != metadata.end()) {
    int depth = 0;
    const auto& s = it->second;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), depth);
    if (ec != std::errc() || end != s.data() + s.size() || depth < 1 || depth > 100000)
      throw InputError(
          fmt::format("channel metadata history_depth: '{}' is not in [1, 100000]", s));
    qos.depth = depth;
  }
  return qos;
}

}  // namespace ambidex::recording
