#pragma once
/// @file
/// A recorded channel keeps the QoS its writer offered, as channel metadata ("reliability",
/// "durability", "history_depth"), so that a replay offers the same QoS and every reader that
/// matched the original writer matches the replayed one.
#include <map>
#include <string>

#include "framework/runtime/component/port_spec.hpp"

namespace ambidex::recording {

std::map<std::string, std::string> ChannelMetadata(const component::Qos& qos);
/// The QoS a channel's metadata names; what it omits (a file from another recorder) is the
/// port default: reliable, volatile, depth 10.
/// @throws InputError naming the key for a value it does not know.
component::Qos ChannelQos(const std::map<std::string, std::string>& metadata);

}  // namespace ambidex::recording
