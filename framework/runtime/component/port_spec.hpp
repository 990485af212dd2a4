#pragma once
/// @file
/// What a component declares about a port: its name, direction, message type, default topic and
/// QoS. The graph validator matches writers and readers of one topic on these, so that a type or
/// QoS mismatch is an error before anything runs instead of a silent non-delivery.
#include <cstdint>
#include <string>

namespace ambidex::component {

enum class Reliability { kBestEffort, kReliable };
enum class Durability { kVolatile, kTransientLocal };

/// The subset of DDS QoS that Ambidex ports expose. Defaults: reliable, keep-last 10, volatile.
struct Qos {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  std::int32_t depth = 10;  ///< keep-last history depth (>= 1)

  static Qos Reliable(std::int32_t depth = 10) {
    return {Reliability::kReliable, Durability::kVolatile, depth};
  }
  static Qos BestEffort(std::int32_t depth = 1) {
    return {Reliability::kBestEffort, Durability::kVolatile, depth};
  }
  /// Late joiners receive the last `depth` samples (a latched topic, like a scene or a plan).
  static Qos Latched(std::int32_t depth = 1) {
    return {Reliability::kReliable, Durability::kTransientLocal, depth};
  }
};

/// Request-vs-offered compatibility as DDS defines it: a reliable reader needs a reliable writer;
/// a transient-local reader needs a transient-local writer. Returns "" when compatible, else why.
std::string CheckCompatible(const Qos& writer, const Qos& reader);

enum class PortDirection { kInput, kOutput };

struct PortSpec {
  std::string name;  ///< unique within the component, non-empty
  PortDirection direction = PortDirection::kInput;
  std::string type_name;  ///< the IDL type, e.g. "ambidex::msgs::JointState"
  std::string topic;      ///< default topic; a graph remap replaces it
  Qos qos;
};

const char* ToString(Reliability r);
const char* ToString(Durability d);

}  // namespace ambidex::component
