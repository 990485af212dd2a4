#pragma once
/// @file
/// Typed DDS readers. Take() deserializes the received samples into buffers that the reader
/// allocates once and reuses (so a sample with strings or sequences reuses their memory instead
/// of allocating per sample, and no loan has to be returned), and lends each to a callback. A
/// concurrent or nested Take() on the same reader, which would share those buffers, falls back
/// to Cyclone's loans. TakeSerialized() hands out the samples as they came over the wire, for a
/// recorder that stores them without decoding.
///
/// A type that Cyclone 0.10.2's own reader can abort on (NeedsCheckedReads, cdr_stream.hpp: the
/// perception and planning messages, whose appendable structs hold appendable structs) is taken
/// serialized and read through ReadCdr, so that a malformed sample from another participant is
/// dropped, logged once per reader and counted, instead of ending the process.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "framework/runtime/component/port_spec.hpp"
#include "framework/runtime/transport/entity.hpp"
#include "framework/runtime/transport/message_traits.hpp"
#include "framework/runtime/transport/participant.hpp"

namespace ambidex::transport {

/// The type-erased part of a reader: topic + reader entity with explicit QoS.
class ReaderBase {
 public:
  /// @throws TransportError when Cyclone refuses the topic name or QoS.
  ReaderBase(const Participant& participant, const dds_topic_descriptor* descriptor,
             const std::string& topic, const component::Qos& qos);
  /// Frees the sample buffers (and what their strings and sequences hold).
  virtual ~ReaderBase();
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;

  /// Number of writers currently matched.
  std::uint32_t matched_writers() const;
  /// Blocks until at least `count` writers are matched or `timeout` passes.
  bool WaitForWriters(std::uint32_t count, std::chrono::nanoseconds timeout) const;

  const std::string& topic() const { return topic_name_; }
  /// TopicId(topic()) (write_log.hpp): the executor's key for topic-aware draining.
  std::uint32_t topic_id() const { return topic_id_; }
  Handle handle() const { return reader_.get(); }

  using RawVisitor = void (*)(const void* sample, void* context);
  /// Takes up to `max_samples` samples and calls visit(sample, context) for each one with valid
  /// data, in reception order; returns how many were visited. The sample is valid only during
  /// the call. Safe to call from several threads (see the file comment); a throwing `visit`
  /// leaves the reader usable (the samples after it in the same take are dropped).
  /// @throws TransportError on a DDS failure; whatever `visit` throws.
  int TakeRaw(int max_samples, RawVisitor visit, void* context);

  /// A sample in its serialized form: CDR with its 4-byte encapsulation header, as the writer
  /// sent it, and the writer's source timestamp (ns since the Unix epoch).
  struct SerializedSample {
    std::span<const std::uint8_t> cdr;
    std::int64_t source_timestamp = 0;
  };
  using SerializedVisitor = void (*)(const SerializedSample& sample, void* context);
  /// Takes up to `max_samples` samples without deserializing them and calls visit(sample,
  /// context) for each one with valid data; returns how many were visited. The bytes are valid
  /// only during the call and live in a buffer the reader reuses (no allocation in steady
  /// state). Not to be called concurrently with itself.
  /// @throws TransportError on a DDS failure; whatever `visit` throws.
  int TakeSerialized(int max_samples, SerializedVisitor visit, void* context);

  /// Samples dropped because they could not be read (checked reads only; see the file comment).
  std::uint64_t dropped_samples() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  static constexpr int kBatch = 16;  ///< samples per dds_take
  /// Where a checked read puts one sample: the sample, the serialized bytes and ReadCdr's copy.
  struct CheckedBuffers {
    void* sample;
    std::vector<std::uint8_t>& bytes;
    std::vector<std::uint64_t>& scratch;
  };
  int TakeLoaned(int max_samples, RawVisitor visit, void* context);
  int TakeChecked(int max_samples, RawVisitor visit, void* context, const CheckedBuffers& into);
  int TakeBusyChecked(int max_samples, RawVisitor visit, void* context);
  void Drop(const char* why);
  /// Takes serialized samples into `bytes` and calls visit for each one with valid data.
  int TakeCdr(int max_samples, std::vector<std::uint8_t>& bytes, SerializedVisitor visit,
              void* context);

  std::string topic_name_;
  std::uint32_t topic_id_;
  const dds_topic_descriptor* descriptor_;
  /// kBatch samples of descriptor_->m_size bytes, zeroed at construction.
  std::unique_ptr<unsigned char[]> buffer_;
  std::atomic<bool> buffer_busy_{false};
  std::vector<std::uint8_t> serialized_;  ///< TakeSerialized's copy of one sample
  bool checked_reads_;                    ///< NeedsCheckedReads(*descriptor_)
  std::vector<std::uint64_t> scratch_;    ///< ReadCdr's aligned copy (checked reads)
  std::atomic<std::uint64_t> dropped_{0};
  Entity topic_;
  Entity reader_;
};

/// A reader of message type T.
template <Message T>
class Subscriber final : public ReaderBase {
 public:
  Subscriber(const Participant& participant, const std::string& topic, const component::Qos& qos)
      : ReaderBase(participant, MessageTraits<T>::Descriptor(), topic, qos) {}

  /// Takes up to `max_samples` samples, calling fn(const T&) for each; returns the count.
  /// The reference is valid only during the call.
  template <class F>
  int Take(F&& fn, int max_samples = 64) {
    return TakeRaw(
        max_samples,
        [](const void* sample, void* context) {
          (*static_cast<std::remove_reference_t<F>*>(context))(*static_cast<const T*>(sample));
        },
        const_cast<void*>(static_cast<const void*>(std::addressof(fn))));
  }
};

}  // namespace ambidex::transport
