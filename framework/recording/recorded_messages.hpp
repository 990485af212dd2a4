#pragma once
/// @file
/// A recording read back for publishing: the channels of the chosen topics, each with the codec
/// of its type and a sample to decode into, and their messages, every one checked to be valid CDR
/// of its type before anything is published (a corrupt file is refused, not played halfway).
/// What `ambidex replay` (Player) and recording::Playback publish from.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "framework/msgs/codec.hpp"

namespace ambidex::recording {

struct RecordedChannel {
  RecordedChannel(std::string topic, const msgs::MessageCodec& codec,
                  std::map<std::string, std::string> metadata);
  ~RecordedChannel();
  RecordedChannel(const RecordedChannel&) = delete;
  RecordedChannel& operator=(const RecordedChannel&) = delete;

  /// Decodes `cdr` (valid: it was checked on load) into `sample` and returns it; reuses the
  /// sample's buffers and its own, so a replay's steady state does not allocate.
  const void* Decode(const std::vector<std::uint8_t>& cdr);

  std::string topic;
  const msgs::MessageCodec* codec;
  std::map<std::string, std::string> metadata;  ///< the writer's QoS (channel_qos.hpp)
  void* sample;                                 ///< owned, reused by Decode

 private:
  std::vector<std::uint64_t> scratch_;
};

struct RecordedMessage {
  std::size_t channel;  ///< index in RecordedMessages::channels
  std::uint64_t log_time;
  std::uint64_t publish_time;
  std::vector<std::uint8_t> cdr;
};

struct RecordedMessages {
  std::vector<std::unique_ptr<RecordedChannel>> channels;
  std::vector<RecordedMessage> messages;  ///< in file order
  /// The index of the channel on `topic`, or channels.size().
  std::size_t Find(const std::string& topic) const;
};

/// Reads the channels whose topic `selected` accepts, and their messages.
/// @throws InputError naming the file for a corrupt file, a selected channel that is not "cdr" or
/// whose type this build does not know, or a message that is not valid CDR of its type (with its
/// index and topic).
RecordedMessages LoadRecording(const std::string& path,
                               const std::function<bool(const std::string& topic)>& selected);

/// @throws InputError naming the file when one of `topics` has no channel in `recording`.
void RequireTopics(const std::string& path, const RecordedMessages& recording,
                   const std::vector<std::string>& topics);

}  // namespace ambidex::recording
