#include "framework/runtime/transport/discovery.hpp"

#include <cstring>
#include <thread>

#include <dds/dds.h>

namespace ambidex::transport {

Discovery::Discovery(const Participant& participant) : participant_(participant.handle()) {
  publications_ = Entity(CheckReturn(
      dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr),
      "creating the DCPSPublication reader"));
  subscriptions_ = Entity(CheckReturn(
      dds_create_reader(participant_, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr),
      "creating the DCPSSubscription reader"));
}

std::vector<EndpointInfo> Discovery::Read(Handle reader) {
  dds_guid_t own{};
  CheckReturn(dds_get_guid(participant_, &own), "reading the participant GUID");
  std::vector<EndpointInfo> out;
  constexpr int kBatch = 64;
  void* samples[kBatch] = {};
  dds_sample_info_t infos[kBatch];
  // Read (not take): the cache keeps every alive endpoint for the next call.
  const dds_return_t n =
      dds_read_mask(reader, samples, infos, kBatch, kBatch,
                    DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE);
  CheckReturn(n, "reading discovery data");
  for (int i = 0; i < n; ++i) {
    if (!infos[i].valid_data) continue;
    const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
    EndpointInfo info;
    info.topic = e->topic_name ? e->topic_name : "";
    info.type_name = e->type_name ? e->type_name : "";
    info.local = std::memcmp(&e->participant_key, &own, sizeof(own)) == 0;
    dds_reliability_kind_t reliability;
    dds_duration_t blocking;
    if (dds_qget_reliability(e->qos, &reliability, &blocking)) {
      info.qos.reliability = reliability == DDS_RELIABILITY_RELIABLE
                                 ? component::Reliability::kReliable
                                 : component::Reliability::kBestEffort;
    }
    dds_durability_kind_t durability;
    if (dds_qget_durability(e->qos, &durability)) {
      info.qos.durability = durability == DDS_DURABILITY_VOLATILE
                                ? component::Durability::kVolatile
                                : component::Durability::kTransientLocal;
    }
    dds_history_kind_t history;
    int32_t depth;
    if (dds_qget_history(e->qos, &history, &depth)) info.qos.depth = depth;
    out.push_back(std::move(info));
  }
  if (n > 0) (void)dds_return_loan(reader, samples, n);
  return out;
}

std::vector<EndpointInfo> Discovery::Writers() {
  return Read(publications_.get());
}
std::vector<EndpointInfo> Discovery::Readers() {
  return Read(subscriptions_.get());
}

bool Discovery::WaitForEndpoints(const std::string& topic, std::size_t writers, std::size_t readers,
                                 std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto count = [&](const std::vector<EndpointInfo>& endpoints) {
    std::size_t n = 0;
    for (const auto& e : endpoints)
      n += (e.topic == topic && !e.local) ? 1 : 0;
    return n;
  };
  while (true) {
    if (count(Writers()) >= writers && count(Readers()) >= readers) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace ambidex::transport
