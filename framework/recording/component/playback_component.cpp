#include "framework/recording/component/playback_component.hpp"

#include <algorithm>
#include <cstdint>
#include <map>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/msgs/cdr.hpp"
#include "framework/msgs/codec.hpp"
#include "framework/recording/channel_qos.hpp"
#include "framework/recording/mcap/reader.hpp"
#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/transport/publisher.hpp"

namespace ambidex::recording {

using component::CallbackReturn;
using component::ParamSpec;
using component::ParamType;

namespace {
constexpr const char* kClockTopic = "clock";
}  // namespace

/// The recording cut into steps: per step, its clock message and the messages after it.
struct PlaybackComponent::Script {
  struct Channel {
    std::string topic;
    const msgs::MessageCodec* codec = nullptr;
    std::unique_ptr<transport::WriterBase> writer;  ///< null for the clock
    void* sample = nullptr;
    ~Channel() {
      if (sample) msgs::FreeSample(*codec, sample);
    }
  };
  struct Message {
    std::size_t channel;
    std::uint64_t publish_time;
    std::vector<std::uint8_t> cdr;
  };
  std::vector<std::unique_ptr<Channel>> channels;
  std::vector<Message> messages;  ///< in publish order
  struct Step {
    std::int64_t sim_time_ns;   ///< the step's recorded clock
    std::size_t clock_message;  ///< index in messages
    std::size_t begin, end;     ///< the step's other messages: [begin, end) of messages
  };
  std::vector<Step> steps;
  std::size_t clock_channel = SIZE_MAX;
  std::size_t next_step = 0;
};

PlaybackComponent::PlaybackComponent(const component::ComponentOptions& options)
    : Component(options) {
  ParamSpec file;
  file.name = "file";
  file.type = ParamType::kString;
  file.default_value = std::string();
  file.description = "the MCAP recording to play";
  file.read_only = true;
  file.required = true;
  DeclareParam(std::move(file));
  ParamSpec topics;
  topics.name = "topics";
  topics.type = ParamType::kStringList;
  topics.default_value = std::vector<std::string>();
  topics.description = "the recorded topics to publish besides the clock";
  topics.read_only = true;
  DeclareParam(std::move(topics));
  ParamSpec stand_ins;
  stand_ins.name = "stand_in_readers";
  stand_ins.type = ParamType::kStringList;
  stand_ins.default_value = std::vector<std::string>();
  stand_ins.description = "recorded topics to read and drop (readers the recorded run had)";
  stand_ins.read_only = true;
  DeclareParam(std::move(stand_ins));
  ParamSpec clock;
  clock.name = "publish_clock";
  clock.type = ParamType::kBool;
  clock.default_value = true;
  clock.description = "publish the recorded clock: be the graph's clock driver";
  clock.read_only = true;
  DeclareParam(std::move(clock));
  ParamSpec period;
  period.name = "period_s";
  period.type = ParamType::kDouble;
  period.default_value = 1e-4;
  period.min = 0.0;
  period.min_exclusive = true;
  period.max = 10.0;
  period.description = "wall-clock period of the steps [s] (a late lock-step runs at once)";
  period.read_only = true;
  DeclareParam(std::move(period));
  clock_out_ =
      DeclareOutputPort<ambidex_msgs_Clock>("clock", kClockTopic, component::Qos::BestEffort(1));
  DeclarePeriodic(
      std::chrono::nanoseconds(static_cast<std::int64_t>(GetParam<double>("period_s") * 1e9)),
      [this] { Step(); });
}

PlaybackComponent::~PlaybackComponent() = default;

CallbackReturn PlaybackComponent::on_configure() {
  const std::string path = GetParam<std::string>("file");
  const auto topics = GetParam<std::vector<std::string>>("topics");
  const auto stand_ins = GetParam<std::vector<std::string>>("stand_in_readers");
  std::vector<std::unique_ptr<transport::ReaderBase>> readers;
  auto script = std::make_unique<Script>();
  const mcap::Reader reader(path);
  std::map<std::uint16_t, std::string> schema_names;
  std::map<std::uint16_t, std::size_t> channel_of;
  mcap::Reader::Visitor v;
  v.schema = [&](const mcap::Schema& s) { schema_names[s.id] = s.name; };
  v.channel = [&](const mcap::Channel& c) {
    if (std::find(stand_ins.begin(), stand_ins.end(), c.topic) != stand_ins.end()) {
      const msgs::MessageCodec* codec = msgs::FindCodec(schema_names[c.schema_id]);
      if (codec == nullptr)
        throw InputError(
            fmt::format("{}: channel '{}' has a type this build does not know", path, c.topic));
      component::Qos qos = ChannelQos(c.metadata);
      qos.depth = 1;  // nothing is taken: the history only holds the latest
      readers.push_back(std::make_unique<transport::ReaderBase>(runtime()->participant(),
                                                                codec->descriptor, c.topic, qos));
    }
    const bool clock = c.topic == kClockTopic;
    if (!clock && std::find(topics.begin(), topics.end(), c.topic) == topics.end()) return;
    const msgs::MessageCodec* codec = msgs::FindCodec(schema_names[c.schema_id]);
    if (codec == nullptr)
      throw InputError(fmt::format("{}: channel '{}' has type '{}', which this build does not know",
                                   path, c.topic, schema_names[c.schema_id]));
    auto channel = std::make_unique<Script::Channel>();
    channel->topic = c.topic;
    channel->codec = codec;
    channel->sample = msgs::AllocSample(*codec);
    if (clock) {
      script->clock_channel = script->channels.size();
    } else {  // a topic of `topics`
      channel->writer = std::make_unique<transport::WriterBase>(
          runtime()->participant(), codec->descriptor, c.topic, ChannelQos(c.metadata));
    }
    channel_of[c.id] = script->channels.size();
    script->channels.push_back(std::move(channel));
  };
  v.message = [&](const mcap::MessageView& m) {
    const auto it = channel_of.find(m.channel_id);
    if (it == channel_of.end()) return;
    Script::Channel& c = *script->channels[it->second];
    msgs::DecodeCdr(*c.codec, m.data, c.sample);  // refuse a corrupt file now, not mid-run
    script->messages.push_back({it->second, m.publish_time, {m.data.begin(), m.data.end()}});
  };
  reader.Scan(v);
  for (const auto& t : topics)
    if (std::none_of(script->channels.begin(), script->channels.end(),
                     [&](const auto& c) { return c->topic == t; }))
      throw InputError(fmt::format("{}: topic '{}' is not in the recording", path, t));
  if (readers.size() != stand_ins.size())
    throw InputError(
        fmt::format("{}: not every topic of stand_in_readers is in the recording", path));
  stand_ins_ = std::move(readers);
  // The order the writers sent them in: their source timestamps (one executor thread wrote them
  // all in a lock-step run), not the order the recorder took them per topic.
  std::stable_sort(script->messages.begin(), script->messages.end(),
                   [](const auto& a, const auto& b) { return a.publish_time < b.publish_time; });
  // Steps at the clock messages; what came before the first one has no simulated time.
  if (script->clock_channel == SIZE_MAX)
    throw InputError(fmt::format("{}: no '{}' topic in the recording", path, kClockTopic));
  for (std::size_t i = 0; i < script->messages.size(); ++i) {
    const Script::Message& m = script->messages[i];
    if (m.channel == script->clock_channel) {
      Script::Channel& c = *script->channels[m.channel];
      msgs::DecodeCdr(*c.codec, m.cdr, c.sample);
      const auto& clock_msg = *static_cast<const ambidex_msgs_Clock*>(c.sample);
      script->steps.push_back({msgs::FromTime(clock_msg.sim_time).count(), i, i + 1, i + 1});
    } else if (!script->steps.empty()) {
      script->steps.back().end = i + 1;
    }
  }
  script_ = std::move(script);
  finished_ = script_->steps.empty();
  return CallbackReturn::kSuccess;
}

CallbackReturn PlaybackComponent::on_cleanup() {
  script_.reset();
  stand_ins_.clear();
  return CallbackReturn::kSuccess;
}

void PlaybackComponent::PublishStep(std::size_t step) {
  Script& s = *script_;
  const Script::Step& st = s.steps[step];
  if (publish_clock_) {
    const Script::Message& m = s.messages[st.clock_message];
    Script::Channel& c = *s.channels[m.channel];
    msgs::DecodeCdr(*c.codec, m.cdr, c.sample);
    clock_out_.Publish(*static_cast<const ambidex_msgs_Clock*>(c.sample));
  }
  for (std::size_t i = st.begin; i < st.end; ++i) {
    const Script::Message& m = s.messages[i];
    if (m.channel == s.clock_channel) continue;
    Script::Channel& c = *s.channels[m.channel];
    msgs::DecodeCdr(*c.codec, m.cdr, c.sample);
    c.writer->WriteRaw(c.sample);
  }
}

void PlaybackComponent::Step() {
  if (!script_ || finished_) return;
  Script& s = *script_;
  if (publish_clock_) {
    PublishStep(s.next_step++);
  } else {
    const std::int64_t now = Now().count();
    while (s.next_step < s.steps.size() && s.steps[s.next_step].sim_time_ns <= now)
      PublishStep(s.next_step++);
  }
  finished_ = s.next_step >= s.steps.size();
}

}  // namespace ambidex::recording
