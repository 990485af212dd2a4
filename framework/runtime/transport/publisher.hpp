#pragma once
/// @file
/// Typed DDS writers. Components use them through OutputPort<T> (component.hpp); tools and tests
/// may use them directly. Not copyable; the writer and its topic are deleted on destruction.
#include <chrono>
#include <cstdint>
#include <string>

#include "framework/runtime/component/port_spec.hpp"
#include "framework/runtime/transport/entity.hpp"
#include "framework/runtime/transport/message_traits.hpp"
#include "framework/runtime/transport/participant.hpp"

namespace ambidex::transport {

/// The type-erased part of a writer: topic + writer entity with explicit QoS.
class WriterBase {
 public:
  /// @throws TransportError when Cyclone refuses the topic name or QoS.
  WriterBase(const Participant& participant, const dds_topic_descriptor* descriptor,
             const std::string& topic, const component::Qos& qos);
  virtual ~WriterBase() = default;
  WriterBase(const WriterBase&) = delete;
  WriterBase& operator=(const WriterBase&) = delete;

  /// Writes one sample (a pointer to the generated C struct) and notes its topic in the calling
  /// thread's write log (write_log.hpp). Not real-time safe (DDS may block
  /// up to the reliability max-blocking-time when a reliable reader's history is full).
  /// @throws TransportError on a DDS failure.
  void WriteRaw(const void* sample);

  /// Number of readers currently matched (same topic and type, compatible QoS).
  std::uint32_t matched_readers() const;

  /// Blocks until at least `count` readers are matched or `timeout` passes; returns whether they
  /// are. System tests call this before publishing so that no sample is sent before discovery.
  bool WaitForReaders(std::uint32_t count, std::chrono::nanoseconds timeout) const;

  /// Blocks until every matched reliable reader has acknowledged every sample written so far, or
  /// `timeout` passes; returns whether they have. A test calls it before it looks at what a reader
  /// in another process received.
  bool WaitForAcks(std::chrono::nanoseconds timeout) const;

  const std::string& topic() const { return topic_name_; }
  /// TopicId(topic()): what a write records in this thread's write log (write_log.hpp).
  std::uint32_t topic_id() const { return topic_id_; }
  Handle handle() const { return writer_.get(); }

 private:
  std::string topic_name_;
  std::uint32_t topic_id_;
  Entity topic_;  // declared before writer_: destroyed after it
  Entity writer_;
};

/// A writer of message type T (a generated C struct with MessageTraits).
template <Message T>
class Publisher final : public WriterBase {
 public:
  Publisher(const Participant& participant, const std::string& topic, const component::Qos& qos)
      : WriterBase(participant, MessageTraits<T>::Descriptor(), topic, qos) {}

  /// Publishes `message`. @throws TransportError on a DDS failure.
  void Publish(const T& message) { WriteRaw(&message); }
};

}  // namespace ambidex::transport
