#include "framework/recording/recorded_messages.hpp"

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/msgs/cdr.hpp"
#include "framework/recording/mcap/reader.hpp"

namespace ambidex::recording {

RecordedChannel::RecordedChannel(std::string topic_name, const msgs::MessageCodec& c,
                                 std::map<std::string, std::string> channel_metadata)
    : topic(std::move(topic_name)),
      codec(&c),
      metadata(std::move(channel_metadata)),
      sample(msgs::AllocSample(c)) {}

RecordedChannel::~RecordedChannel() {
  msgs::FreeSample(*codec, sample);
}

const void* RecordedChannel::Decode(const std::vector<std::uint8_t>& cdr) {
  msgs::DecodeCdr(*codec, cdr, sample, scratch_);
  return sample;
}

std::size_t RecordedMessages::Find(const std::string& topic) const {
  for (std::size_t i = 0; i < channels.size(); ++i)
    if (channels[i]->topic == topic) return i;
  return channels.size();
}

RecordedMessages LoadRecording(const std::string& path,
                               const std::function<bool(const std::string& topic)>& selected) {
  RecordedMessages out;
  const mcap::Reader reader(path);
  std::map<std::uint16_t, std::string> schema_names;
  std::map<std::uint16_t, std::size_t> channel_of;  // MCAP channel id -> out.channels index
  mcap::Reader::Visitor v;
  v.schema = [&](const mcap::Schema& s) { schema_names[s.id] = s.name; };
  v.channel = [&](const mcap::Channel& c) {
    if (!selected(c.topic) || channel_of.count(c.id)) return;
    if (c.message_encoding != "cdr")
      throw InputError(fmt::format("{}: channel '{}' has message encoding '{}', not cdr", path,
                                   c.topic, c.message_encoding));
    const std::string& type = schema_names[c.schema_id];
    const msgs::MessageCodec* codec = msgs::FindCodec(type);
    if (codec == nullptr)
      throw InputError(fmt::format("{}: channel '{}' has type '{}', which this build does not know",
                                   path, c.topic, type));
    channel_of[c.id] = out.channels.size();
    out.channels.push_back(std::make_unique<RecordedChannel>(c.topic, *codec, c.metadata));
  };
  v.message = [&](const mcap::MessageView& m) {
    const auto it = channel_of.find(m.channel_id);
    if (it == channel_of.end()) return;  // a topic not selected
    RecordedChannel& c = *out.channels[it->second];
    try {
      msgs::DecodeCdr(*c.codec, m.data, c.sample);  // refuse a corrupt file before playing it
    } catch (const InputError& e) {
      throw InputError(
          fmt::format("{}: message {} on '{}': {}", path, out.messages.size(), c.topic, e.what()));
    }
    out.messages.push_back(
        {it->second, m.log_time, m.publish_time, {m.data.begin(), m.data.end()}});
  };
  reader.Scan(v);
  return out;
}

void RequireTopics(const std::string& path, const RecordedMessages& recording,
                   const std::vector<std::string>& topics) {
  for (const auto& t : topics)
    if (recording.Find(t) == recording.channels.size())
      throw InputError(fmt::format("{}: topic '{}' is not in the recording", path, t));
}

}  // namespace ambidex::recording
