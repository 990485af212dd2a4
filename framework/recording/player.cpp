#include "framework/recording/player.hpp"

#include <algorithm>
#include <thread>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/recording/channel_qos.hpp"
#include "framework/recording/recorded_messages.hpp"
#include "framework/runtime/transport/publisher.hpp"

namespace ambidex::recording {

struct Player::Impl {
  void Load(const transport::Participant& participant, const std::string& path);
  void Publish(const RecordedMessage& m) {
    writers[m.channel]->WriteRaw(recording.channels[m.channel]->Decode(m.cdr));
  }

  PlayerOptions options;
  RecordedMessages recording;
  std::vector<std::unique_ptr<transport::WriterBase>> writers;  ///< one per channel
};

void Player::Impl::Load(const transport::Participant& participant, const std::string& path) {
  recording = LoadRecording(path, [&](const std::string& topic) {
    return options.topics.empty() ||
           std::find(options.topics.begin(), options.topics.end(), topic) != options.topics.end();
  });
  RequireTopics(path, recording, options.topics);
  for (const auto& c : recording.channels) {
    try {
      writers.push_back(std::make_unique<transport::WriterBase>(participant, c->codec->descriptor,
                                                                c->topic, ChannelQos(c->metadata)));
    } catch (const Error& e) {  // metadata this build cannot use, a topic name DDS refuses
      throw InputError(fmt::format("{}: channel '{}': {}", path, c->topic, e.what()));
    }
  }
  std::stable_sort(recording.messages.begin(), recording.messages.end(),
                   [](const auto& a, const auto& b) { return a.log_time < b.log_time; });
}

Player::Player(const transport::Participant& participant, const std::string& path,
               PlayerOptions options)
    : impl_(std::make_unique<Impl>()) {
  if (!(options.rate >= 0.0) || options.rate > 1e6)
    throw InputError(fmt::format("replay rate {} is not in [0, 1e6]", options.rate));
  impl_->options = std::move(options);
  impl_->Load(participant, path);
}

Player::~Player() = default;

bool Player::WaitForReaders(std::uint32_t readers, std::chrono::nanoseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (const auto& w : impl_->writers) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (!w->WaitForReaders(readers, std::max<std::chrono::nanoseconds>(left, {}))) return false;
  }
  return true;
}

std::uint64_t Player::Play(const std::function<bool()>& stop) {
  auto& messages = impl_->recording.messages;
  std::uint64_t published = 0;
  do {
    const auto start = std::chrono::steady_clock::now();
    for (const auto& m : messages) {
      if (impl_->options.rate > 0.0) {
        const double offset_ns =
            static_cast<double>(m.log_time - messages.front().log_time) / impl_->options.rate;
        const auto due = start + std::chrono::nanoseconds(static_cast<std::int64_t>(offset_ns));
        while (std::chrono::steady_clock::now() < due) {
          if (stop()) return published;
          std::this_thread::sleep_until(
              std::min(due, std::chrono::steady_clock::now() + std::chrono::milliseconds(50)));
        }
      }
      if (stop()) return published;
      impl_->Publish(m);
      ++published;
    }
  } while (impl_->options.loop && !messages.empty() && !stop());
  return published;
}

std::size_t Player::message_count() const {
  return impl_->recording.messages.size();
}

std::vector<std::string> Player::topics() const {
  std::vector<std::string> out;
  for (const auto& c : impl_->recording.channels)
    out.push_back(c->topic);
  return out;
}

}  // namespace ambidex::recording
