#include "framework/runtime/component/port_spec.hpp"

namespace ambidex::component {

std::string CheckCompatible(const Qos& writer, const Qos& reader) {
  if (reader.reliability == Reliability::kReliable &&
      writer.reliability != Reliability::kReliable) {
    return "the reader requests reliable delivery but the writer offers best effort";
  }
  if (reader.durability == Durability::kTransientLocal &&
      writer.durability != Durability::kTransientLocal) {
    return "the reader requests transient-local durability but the writer offers volatile";
  }
  return "";
}

const char* ToString(Reliability r) {
  return r == Reliability::kReliable ? "reliable" : "best_effort";
}
const char* ToString(Durability d) {
  return d == Durability::kTransientLocal ? "transient_local" : "volatile";
}

}  // namespace ambidex::component
