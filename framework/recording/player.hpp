#pragma once
/// @file
/// Replays an MCAP recording onto DDS (compare `ros2 bag play`): one writer per recorded channel,
/// of the type its schema names and with the QoS its metadata keeps (channel_qos.hpp), and the
/// messages in log-time order, each decoded and written again, so the readers receive the
/// recorded bytes. With `rate` r > 0 message i goes out at (log_i - log_0) / r after the start;
/// with rate 0 as fast as the writers take them.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "framework/runtime/transport/participant.hpp"

namespace ambidex::recording {

struct PlayerOptions {
  double rate = 1.0;                ///< >= 0; 0 = as fast as possible
  std::vector<std::string> topics;  ///< empty: every channel
  bool loop = false;                ///< start again after the last message, until stopped
};

class Player {
 public:
  /// Reads the recording and creates the writers.
  /// @throws InputError naming the file for a corrupt file, a channel whose schema this build does
  /// not know, a message that is not valid CDR of its type, or a --topics name not recorded.
  Player(const transport::Participant& participant, const std::string& path, PlayerOptions options);
  ~Player();
  Player(const Player&) = delete;
  Player& operator=(const Player&) = delete;

  /// Waits until every writer has at least `readers` matched readers, or `timeout`; returns
  /// whether they have.
  bool WaitForReaders(std::uint32_t readers, std::chrono::nanoseconds timeout) const;
  /// Publishes the messages (see the file comment) until the end, or `stop()` is true.
  /// Returns how many were published.
  std::uint64_t Play(const std::function<bool()>& stop);

  std::size_t message_count() const;
  std::vector<std::string> topics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ambidex::recording
