#include "framework/recording/component/playback_component.hpp"

#include <algorithm>
#include <cstdint>

#include "framework/recording/channel_qos.hpp"
#include "framework/recording/recorded_messages.hpp"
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
  RecordedMessages recording;                                   ///< messages in publish order
  std::vector<std::unique_ptr<transport::WriterBase>> writers;  ///< per channel; null: no writer
  struct Step {
    std::int64_t sim_time_ns;   ///< the step's recorded clock
    std::size_t clock_message;  ///< index in recording.messages
    std::size_t begin, end;     ///< the step's other messages: [begin, end)
  };
  std::vector<Step> steps;
  std::size_t clock_channel = 0;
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
  auto contains = [](const std::vector<std::string>& list, const std::string& topic) {
    return std::find(list.begin(), list.end(), topic) != list.end();
  };
  auto script = std::make_unique<Script>();
  script->recording = LoadRecording(path, [&](const std::string& topic) {
    return topic == kClockTopic || contains(topics, topic) || contains(stand_ins, topic);
  });
  RecordedMessages& rec = script->recording;
  RequireTopics(path, rec, topics);
  RequireTopics(path, rec, stand_ins);
  RequireTopics(path, rec, {kClockTopic});
  script->clock_channel = rec.Find(kClockTopic);
  std::vector<std::unique_ptr<transport::ReaderBase>> readers;
  for (const auto& c : rec.channels) {
    std::unique_ptr<transport::WriterBase> writer;
    if (contains(topics, c->topic))
      writer = std::make_unique<transport::WriterBase>(
          runtime()->participant(), c->codec->descriptor, c->topic, ChannelQos(c->metadata));
    script->writers.push_back(std::move(writer));
    if (contains(stand_ins, c->topic)) {
      component::Qos qos = ChannelQos(c->metadata);
      qos.depth = 1;  // nothing is taken: the history only holds the latest
      readers.push_back(std::make_unique<transport::ReaderBase>(
          runtime()->participant(), c->codec->descriptor, c->topic, qos));
    }
  }
  stand_ins_ = std::move(readers);
  // The order the writers sent them in: their source timestamps (one executor thread wrote them
  // all in a lock-step run), not the order the recorder took them per topic.
  std::stable_sort(rec.messages.begin(), rec.messages.end(),
                   [](const auto& a, const auto& b) { return a.publish_time < b.publish_time; });
  // Steps at the clock messages; what came before the first one has no simulated time.
  for (std::size_t i = 0; i < rec.messages.size(); ++i) {
    const RecordedMessage& m = rec.messages[i];
    if (m.channel == script->clock_channel) {
      const auto* clock =
          static_cast<const ambidex_msgs_Clock*>(rec.channels[m.channel]->Decode(m.cdr));
      script->steps.push_back({msgs::FromTime(clock->sim_time).count(), i, i + 1, i + 1});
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
  RecordedMessages& rec = s.recording;
  const Script::Step& st = s.steps[step];
  if (publish_clock_) {
    const RecordedMessage& m = rec.messages[st.clock_message];
    clock_out_.Publish(
        *static_cast<const ambidex_msgs_Clock*>(rec.channels[m.channel]->Decode(m.cdr)));
  }
  for (std::size_t i = st.begin; i < st.end; ++i) {
    const RecordedMessage& m = rec.messages[i];
    if (const auto& writer = s.writers[m.channel])  // the clock and the stand-ins have none
      writer->WriteRaw(rec.channels[m.channel]->Decode(m.cdr));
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
