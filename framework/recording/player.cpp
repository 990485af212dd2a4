#include "framework/recording/player.hpp"

#include <algorithm>
#include <map>
#include <thread>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/msgs/cdr.hpp"
#include "framework/msgs/codec.hpp"
#include "framework/recording/channel_qos.hpp"
#include "framework/recording/mcap/reader.hpp"
#include "framework/runtime/transport/publisher.hpp"

namespace ambidex::recording {

struct Player::Impl {
  struct Channel {
    std::string topic;
    const msgs::MessageCodec* codec = nullptr;
    std::unique_ptr<transport::WriterBase> writer;
    void* sample = nullptr;
    ~Channel() {
      if (sample) msgs::FreeSample(*codec, sample);
    }
  };
  struct Message {
    std::size_t channel;
    std::uint64_t log_time;
    std::vector<std::uint8_t> cdr;
  };

  bool Selected(const std::string& topic) const {
    return options.topics.empty() ||
           std::find(options.topics.begin(), options.topics.end(), topic) != options.topics.end();
  }

  void Load(const transport::Participant& participant, const std::string& path);
  void Publish(const Message& m) {
    Channel& c = *channels[m.channel];
    msgs::DecodeCdr(*c.codec, m.cdr, c.sample);
    c.writer->WriteRaw(c.sample);
  }

  PlayerOptions options;
  std::vector<std::unique_ptr<Channel>> channels;
  std::vector<Message> messages;
};

void Player::Impl::Load(const transport::Participant& participant, const std::string& path) {
  const mcap::Reader reader(path);
  std::map<std::uint16_t, std::string> schema_names;
  std::map<std::uint16_t, std::size_t> channel_of;  // MCAP channel id -> channels index
  mcap::Reader::Visitor v;
  v.schema = [&](const mcap::Schema& s) { schema_names[s.id] = s.name; };
  v.channel = [&](const mcap::Channel& c) {
    if (!Selected(c.topic) || channel_of.count(c.id)) return;
    if (c.message_encoding != "cdr")
      throw InputError(fmt::format("{}: channel '{}' has message encoding '{}', not cdr", path,
                                   c.topic, c.message_encoding));
    const std::string& type = schema_names[c.schema_id];
    const msgs::MessageCodec* codec = msgs::FindCodec(type);
    if (codec == nullptr)
      throw InputError(fmt::format("{}: channel '{}' has type '{}', which this build does not know",
                                   path, c.topic, type));
    auto channel = std::make_unique<Channel>();
    channel->topic = c.topic;
    channel->codec = codec;
    channel->sample = msgs::AllocSample(*codec);
    try {
      channel->writer = std::make_unique<transport::WriterBase>(participant, codec->descriptor,
                                                                c.topic, ChannelQos(c.metadata));
    } catch (const Error& e) {  // metadata this build cannot use, a topic name DDS refuses
      throw InputError(fmt::format("{}: channel '{}': {}", path, c.topic, e.what()));
    }
    channel_of[c.id] = channels.size();
    channels.push_back(std::move(channel));
  };
  v.message = [&](const mcap::MessageView& m) {
    const auto it = channel_of.find(m.channel_id);
    if (it == channel_of.end()) return;  // a topic not selected
    Channel& c = *channels[it->second];
    try {
      msgs::DecodeCdr(*c.codec, m.data, c.sample);  // refuse a corrupt file before playing it
    } catch (const InputError& e) {
      throw InputError(
          fmt::format("{}: message {} on '{}': {}", path, messages.size(), c.topic, e.what()));
    }
    messages.push_back({it->second, m.log_time, {m.data.begin(), m.data.end()}});
  };
  reader.Scan(v);
  for (const auto& t : options.topics)
    if (std::none_of(channels.begin(), channels.end(),
                     [&](const auto& c) { return c->topic == t; }))
      throw InputError(fmt::format("{}: topic '{}' is not in the recording", path, t));
  std::stable_sort(messages.begin(), messages.end(),
                   [](const Message& a, const Message& b) { return a.log_time < b.log_time; });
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
  for (const auto& c : impl_->channels) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (!c->writer->WaitForReaders(readers, std::max<std::chrono::nanoseconds>(left, {})))
      return false;
  }
  return true;
}

std::uint64_t Player::Play(const std::function<bool()>& stop) {
  auto& messages = impl_->messages;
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
  return impl_->messages.size();
}

std::vector<std::string> Player::topics() const {
  std::vector<std::string> out;
  for (const auto& c : impl_->channels)
    out.push_back(c->topic);
  return out;
}

}  // namespace ambidex::recording
