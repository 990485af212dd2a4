#include "framework/runtime/transport/subscriber.hpp"

#include <algorithm>
#include <thread>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <fmt/format.h>

#include "framework/runtime/transport/qos.hpp"
#include "framework/runtime/transport/write_log.hpp"

namespace ambidex::transport {

ReaderBase::ReaderBase(const Participant& participant, const dds_topic_descriptor* descriptor,
                       const std::string& topic, const component::Qos& qos)
    : topic_name_(topic),
      topic_id_(TopicId(topic)),
      descriptor_(descriptor),
      buffer_(new unsigned char[static_cast<std::size_t>(kBatch) * descriptor->m_size]()) {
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

ReaderBase::~ReaderBase() {
  for (int i = 0; i < kBatch; ++i)
    dds_sample_free(buffer_.get() + static_cast<std::size_t>(i) * descriptor_->m_size, descriptor_,
                    DDS_FREE_CONTENTS);
}

int ReaderBase::TakeRaw(int max_samples, RawVisitor visit, void* context) {
  if (buffer_busy_.exchange(true, std::memory_order_acquire))
    return TakeLoaned(max_samples, visit, context);
  struct Release {
    std::atomic<bool>& busy;
    ~Release() { busy.store(false, std::memory_order_release); }
  } release{buffer_busy_};
  int visited = 0;
  while (visited < max_samples) {
    // Cyclone deserializes into these samples, reusing the memory of their strings and
    // sequences from the previous take (freed in the destructor).
    void* samples[kBatch];
    for (int i = 0; i < kBatch; ++i)
      samples[i] = buffer_.get() + static_cast<std::size_t>(i) * descriptor_->m_size;
    dds_sample_info_t infos[kBatch];
    const int want = std::min(kBatch, max_samples - visited);
    const dds_return_t n = dds_take(reader_.get(), samples, infos, static_cast<std::size_t>(want),
                                    static_cast<std::uint32_t>(want));
    if (n < 0) CheckReturn(n, fmt::format("taking from '{}'", topic_name_));
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      ++visited;
      visit(samples[i], context);
    }
    if (n < want) break;
  }
  return visited;
}

int ReaderBase::TakeLoaned(int max_samples, RawVisitor visit, void* context) {
  int visited = 0;
  while (visited < max_samples) {
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const int want = std::min(kBatch, max_samples - visited);
    const dds_return_t n = dds_take(reader_.get(), samples, infos, static_cast<std::size_t>(want),
                                    static_cast<std::uint32_t>(want));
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
    if (n < want) break;
  }
  return visited;
}

int ReaderBase::TakeSerialized(int max_samples, SerializedVisitor visit, void* context) {
  int visited = 0;
  while (visited < max_samples) {
    ddsi_serdata* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const int want = std::min(kBatch, max_samples - visited);
    const dds_return_t n =
        dds_takecdr(reader_.get(), samples, static_cast<std::uint32_t>(want), infos, DDS_ANY_STATE);
    if (n < 0) CheckReturn(n, fmt::format("taking serialized samples from '{}'", topic_name_));
    if (n == 0) break;
    struct Unref {
      ddsi_serdata** samples;
      int n;
      ~Unref() {
        for (int i = 0; i < n; ++i)
          ddsi_serdata_unref(samples[i]);
      }
    } unref{samples, n};
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      const std::uint32_t size = ddsi_serdata_size(samples[i]);
      if (serialized_.size() < size) serialized_.resize(size);
      ddsi_serdata_to_ser(samples[i], 0, size, serialized_.data());
      ++visited;
      visit({std::span<const std::uint8_t>(serialized_.data(), size), infos[i].source_timestamp},
            context);
    }
    if (n < want) break;
  }
  return visited;
}

}  // namespace ambidex::transport
