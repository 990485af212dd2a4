#pragma once
/// @file
/// A DDS waitset with a wake-up guard: the executor's one blocking point. Readers are attached
/// through read conditions (triggered while the reader holds any sample), so a partially drained
/// reader triggers again and no wake-up is lost.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>

#include "framework/runtime/transport/entity.hpp"
#include "framework/runtime/transport/participant.hpp"
#include "framework/runtime/transport/subscriber.hpp"

namespace ambidex::transport {

class WaitSet final {
 public:
  /// @throws TransportError.
  explicit WaitSet(const Participant& participant);
  WaitSet(const WaitSet&) = delete;
  WaitSet& operator=(const WaitSet&) = delete;

  /// Attaches a read condition on `reader`; Wait() reports `token` (non-zero) while the reader
  /// holds samples. Destroying (or Reset()) the returned entity detaches it. Thread-safe.
  /// @throws TransportError; std::invalid_argument for token 0.
  Entity AttachReader(const ReaderBase& reader, std::intptr_t token);

  /// Makes a pending or the next Wait() return early. Thread-safe (not async-signal-safe).
  void Wake();

  /// Blocks until a reader condition triggers, Wake() is called, or `timeout` passes. Writes the
  /// tokens of triggered readers into `tokens` and returns how many (0 on wake-up or timeout).
  std::size_t Wait(std::chrono::nanoseconds timeout, std::span<std::intptr_t> tokens);

 private:
  Entity waitset_;
  Entity guard_;
};

}  // namespace ambidex::transport
