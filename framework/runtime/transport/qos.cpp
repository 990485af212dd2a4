#include "framework/runtime/transport/qos.hpp"

#include <dds/dds.h>
#include <fmt/format.h>

#include "framework/common/error.hpp"

namespace ambidex::transport {

void QosDeleter::operator()(dds_qos* qos) const {
  dds_delete_qos(qos);
}

DdsQos ToDdsQos(const component::Qos& qos) {
  if (qos.depth < 1) throw TransportError(fmt::format("QoS history depth {} < 1", qos.depth));
  DdsQos out(dds_create_qos());
  dds_qset_reliability(out.get(),
                       qos.reliability == component::Reliability::kReliable
                           ? DDS_RELIABILITY_RELIABLE
                           : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(1));
  dds_qset_durability(out.get(), qos.durability == component::Durability::kTransientLocal
                                     ? DDS_DURABILITY_TRANSIENT_LOCAL
                                     : DDS_DURABILITY_VOLATILE);
  dds_qset_history(out.get(), DDS_HISTORY_KEEP_LAST, qos.depth);
  return out;
}

}  // namespace ambidex::transport
