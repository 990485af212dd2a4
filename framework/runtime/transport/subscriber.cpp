#include "framework/runtime/transport/subscriber.hpp"

#include <algorithm>
#include <thread>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "framework/common/error.hpp"
#include "framework/runtime/transport/cdr_stream.hpp"

#include "framework/runtime/transport/qos.hpp"
#include "framework/runtime/transport/write_log.hpp"

namespace ambidex::transport {

ReaderBase::ReaderBase(const Participant& participant, const dds_topic_descriptor* descriptor,
                       const std::string& topic, const component::Qos& qos)
    : topic_name_(topic),
      topic_id_(TopicId(topic)),
      descriptor_(descriptor),
      buffer_(new unsigned char[static_cast<std::size_t>(kBatch) * descriptor->m_size]()),
      checked_reads_(NeedsCheckedReads(*descriptor)) {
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
    return checked_reads_ ? TakeBusyChecked(max_samples, visit, context)
                          : TakeLoaned(max_samples, visit, context);
  struct Release {
    std::atomic<bool>& busy;
    ~Release() { busy.store(false, std::memory_order_release); }
  } release{buffer_busy_};
  if (checked_reads_)
    return TakeChecked(max_samples, visit, context, {buffer_.get(), serialized_, scratch_});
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
  return TakeCdr(max_samples, serialized_, visit, context);
}

int ReaderBase::TakeCdr(int max_samples, std::vector<std::uint8_t>& bytes, SerializedVisitor visit,
                        void* context) {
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
      if (bytes.size() < size) bytes.resize(size);
      ddsi_serdata_to_ser(samples[i], 0, size, bytes.data());
      ++visited;
      visit({std::span<const std::uint8_t>(bytes.data(), size), infos[i].source_timestamp},
            context);
    }
    if (n < want) break;
  }
  return visited;
}

int ReaderBase::TakeChecked(int max_samples, RawVisitor visit, void* context,
                            const CheckedBuffers& into) {
  struct Read {
    ReaderBase& reader;
    const CheckedBuffers& into;
    RawVisitor visit;
    void* context;
    int read = 0;
  } read{*this, into, visit, context};
  TakeCdr(
      max_samples, into.bytes,
      [](const SerializedSample& serialized, void* c) {
        Read& r = *static_cast<Read*>(c);
        try {
          ReadCdr(*r.reader.descriptor_, r.reader.topic_name_, serialized.cdr, r.into.sample,
                  r.into.scratch);
        } catch (const InputError& e) {
          r.reader.Drop(e.what());
          return;
        }
        ++r.read;
        r.visit(r.into.sample, r.context);
      },
      &read);
  return read.read;
}

int ReaderBase::TakeBusyChecked(int max_samples, RawVisitor visit, void* context) {
  struct OwnSample {
    const dds_topic_descriptor* descriptor;
    void* sample = dds_alloc(descriptor->m_size);
    ~OwnSample() { dds_sample_free(sample, descriptor, DDS_FREE_ALL); }
  } own{descriptor_};
  std::vector<std::uint8_t> bytes;
  std::vector<std::uint64_t> scratch;
  return TakeChecked(max_samples, visit, context, {own.sample, bytes, scratch});
}

void ReaderBase::Drop(const char* why) {
  if (dropped_.fetch_add(1, std::memory_order_relaxed) == 0)
    spdlog::warn("reader of '{}' dropped a sample it cannot read (later ones are counted): {}",
                 topic_name_, why);
}

}  // namespace ambidex::transport
