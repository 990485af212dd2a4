#pragma once
/// @file
/// Typed DDS readers. Take() lends the received samples to a callback without copying them
/// (Cyclone loans) and returns the loan afterwards, also when the callback throws.
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>

#include "framework/component/port_spec.hpp"
#include "framework/transport/entity.hpp"
#include "framework/transport/message_traits.hpp"
#include "framework/transport/participant.hpp"

namespace ambidex::transport {

/// The type-erased part of a reader: topic + reader entity with explicit QoS.
class ReaderBase {
 public:
  /// @throws TransportError when Cyclone refuses the topic name or QoS.
  ReaderBase(const Participant& participant, const dds_topic_descriptor* descriptor,
             const std::string& topic, const component::Qos& qos);
  virtual ~ReaderBase() = default;
  ReaderBase(const ReaderBase&) = delete;
  ReaderBase& operator=(const ReaderBase&) = delete;

  /// Number of writers currently matched.
  std::uint32_t matched_writers() const;
  /// Blocks until at least `count` writers are matched or `timeout` passes.
  bool WaitForWriters(std::uint32_t count, std::chrono::nanoseconds timeout) const;

  const std::string& topic() const { return topic_name_; }
  Handle handle() const { return reader_.get(); }

  using RawVisitor = void (*)(const void* sample, void* context);
  /// Takes up to `max_samples` samples and calls visit(sample, context) for each one with valid
  /// data; returns how many were visited. The loan is returned even if `visit` throws.
  int TakeRaw(int max_samples, RawVisitor visit, void* context);

 private:
  std::string topic_name_;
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
