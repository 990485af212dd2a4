#pragma once
/// @file
/// What DDS discovery knows about the readers and writers in the domain (Cyclone's built-in
/// DCPSPublication / DCPSSubscription topics). System tests wait on it until every endpoint of a
/// graph has appeared; `ambidex topic list` prints it.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "framework/runtime/component/port_spec.hpp"
#include "framework/runtime/transport/entity.hpp"
#include "framework/runtime/transport/participant.hpp"

namespace ambidex::transport {

struct EndpointInfo {
  std::string topic;
  std::string type_name;  ///< the IDL type name, e.g. "ambidex::msgs::Counter"
  component::Qos qos;     ///< reliability, durability and history depth as offered / requested
  bool local = false;     ///< belongs to this participant
};

class Discovery final {
 public:
  /// @throws TransportError.
  explicit Discovery(const Participant& participant);

  /// The alive writers / readers known now (remote ones appear after discovery, ~ms on loopback).
  std::vector<EndpointInfo> Writers();
  std::vector<EndpointInfo> Readers();

  /// Waits until `topic` has at least `writers` writers and `readers` readers that are not local
  /// to this participant; returns whether it happened within `timeout`.
  bool WaitForEndpoints(const std::string& topic, std::size_t writers, std::size_t readers,
                        std::chrono::nanoseconds timeout);

 private:
  std::vector<EndpointInfo> Read(Handle reader);
  Handle participant_;
  Entity publications_;
  Entity subscriptions_;
};

}  // namespace ambidex::transport
