#pragma once
/// @file
/// Conversion of component::Qos to Cyclone QoS. Both readers and writers get every policy set
/// explicitly: Cyclone's defaults differ between them (readers best effort, writers reliable).
#include <memory>

#include "framework/runtime/component/port_spec.hpp"

struct dds_qos;  // Cyclone's dds_qos_t

namespace ambidex::transport {

struct QosDeleter {
  void operator()(dds_qos* qos) const;
};
using DdsQos = std::unique_ptr<dds_qos, QosDeleter>;

/// A Cyclone QoS with reliability, durability and keep-last history `depth` set from `qos`.
/// @throws TransportError when qos.depth < 1.
DdsQos ToDdsQos(const component::Qos& qos);

}  // namespace ambidex::transport
