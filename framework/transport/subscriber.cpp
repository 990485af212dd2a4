#include "framework/transport/subscriber.hpp"

#include <thread>

#include <dds/dds.h>
#include <fmt/format.h>

#include "framework/transport/qos.hpp"

namespace ambidex::transport {

ReaderBase::ReaderBase(const Participant& participant, const dds_topic_descriptor* descriptor,
                       const std::string& topic, const component::Qos& qos)
    : topic_name_(topic) {
  const DdsQos dds_qos = ToDdsQos(qos);  // on the reader only (see CreateTopic)
  topic_ = CreateTopic(participant, descriptor, topic);
  reader_ = Entity(
      CheckReturn(dds_create_reader(participant.handle(), topic_.get(), dds_qos.get(), nullptr),
                  fmt::format("creating a reader on '{}'", topic)));
}

std::uint32_t ReaderBase::matched_writers() const {
  dds_subscription_matched_status_t status;
  CheckReturn(dds_get_subscription_matched_status(reader_.get(), &status),
              fmt::format("matched status of '{}'", topic_name_));
  return status.current_count;
}

bool ReaderBase::WaitForWriters(std::uint32_t count, std::chrono::nanoseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (matched_writers() < count) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

int ReaderBase::TakeRaw(int max_samples, RawVisitor visit, void* context) {
  constexpr int kBatch = 16;
  int visited = 0;
  while (visited < max_samples) {
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(reader_.get(), samples, infos, kBatch, kBatch);
    if (n < 0) CheckReturn(n, fmt::format("taking from '{}'", topic_name_));
    if (n == 0) break;
    struct LoanGuard {
      dds_entity_t reader;
      void** samples;
      int n;
      ~LoanGuard() { (void)dds_return_loan(reader, samples, n); }
    } guard{reader_.get(), samples, n};
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      ++visited;
      visit(samples[i], context);
    }
    if (n < kBatch) break;
  }
  return visited;
}

}  // namespace ambidex::transport
