#include "framework/recording/recorder.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <thread>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "framework/msgs/codec.hpp"
#include "framework/msgs/idl_schema.hpp"
#include "framework/recording/channel_qos.hpp"
#include "framework/runtime/transport/discovery.hpp"
#include "framework/runtime/transport/subscriber.hpp"

namespace ambidex::recording {

struct Recorder::Impl {
  struct Topic {
    std::string name;
    std::uint16_t channel;
    std::uint32_t sequence = 0;
    std::unique_ptr<transport::ReaderBase> reader;
  };

  Impl(const transport::Participant& p, const std::string& path, RecorderOptions o)
      : participant(p), options(std::move(o)), writer(path, options.writer), discovery(p) {}

  bool Selected(const std::string& topic) const {
    return options.all ||
           std::find(options.topics.begin(), options.topics.end(), topic) != options.topics.end();
  }

  std::uint16_t SchemaOf(const std::string& type_name) {
    if (const auto it = schemas.find(type_name); it != schemas.end()) return it->second;
    const std::string idl = msgs::IdlSchema(type_name);
    const auto id =
        writer.AddSchema(type_name, idl.empty() ? "" : "omgidl",
                         {reinterpret_cast<const std::uint8_t*>(idl.data()), idl.size()});
    schemas.emplace(type_name, id);
    return id;
  }

  void Add(const transport::EndpointInfo& w, const msgs::MessageCodec& codec) {
    component::Qos qos = w.qos;
    qos.depth = options.depth;
    auto metadata = ChannelMetadata(w.qos);
    for (const auto& prefix : options.ground_truth_prefixes)
      if (w.topic.rfind(prefix, 0) == 0) metadata["ground_truth"] = "true";
    auto topic = std::make_unique<Topic>();
    topic->name = w.topic;
    topic->channel = writer.AddChannel(SchemaOf(w.type_name), w.topic, "cdr", metadata);
    topic->reader =
        std::make_unique<transport::ReaderBase>(participant, codec.descriptor, w.topic, qos);
    topics.push_back(std::move(topic));
  }

  const transport::Participant& participant;
  RecorderOptions options;
  mcap::Writer writer;
  transport::Discovery discovery;
  std::vector<std::unique_ptr<Topic>> topics;
  std::map<std::string, std::uint16_t> schemas;
  std::set<std::string> skipped;
};

Recorder::Recorder(const transport::Participant& participant, const std::string& path,
                   RecorderOptions options)
    : impl_(std::make_unique<Impl>(participant, path, std::move(options))) {}

Recorder::~Recorder() = default;

int Recorder::Discover() {
  int added = 0;
  for (const auto& w : impl_->discovery.Writers()) {
    if (w.local || !impl_->Selected(w.topic)) continue;
    const bool known = std::any_of(impl_->topics.begin(), impl_->topics.end(),
                                   [&](const auto& t) { return t->name == w.topic; });
    if (known) continue;
    const msgs::MessageCodec* codec = msgs::FindCodec(w.type_name);
    if (codec == nullptr) {
      if (impl_->skipped.insert(w.topic).second)
        spdlog::warn(
            "record: topic '{}' has type '{}', which this build does not know; not "
            "recorded",
            w.topic, w.type_name);
      continue;
    }
    impl_->Add(w, *codec);
    ++added;
  }
  return added;
}

bool Recorder::WaitForTopics(const std::vector<std::string>& topics,
                             std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  auto ready = [&](const std::string& name) {
    return std::any_of(impl_->topics.begin(), impl_->topics.end(), [&](const auto& t) {
      return t->name == name && t->reader->matched_writers() > 0;
    });
  };
  while (true) {
    Discover();
    if (std::all_of(topics.begin(), topics.end(), ready)) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

int Recorder::Poll() {
  int total = 0;
  for (auto& topic : impl_->topics) {
    struct Context {
      Impl& impl;
      Impl::Topic& topic;
    } context{*impl_, *topic};
    total += topic->reader->TakeSerialized(
        1 << 20,
        [](const transport::ReaderBase::SerializedSample& s, void* c) {
          auto& ctx = *static_cast<Context*>(c);
          const auto now = std::chrono::system_clock::now().time_since_epoch();
          ctx.impl.writer.Write(
              {ctx.topic.channel, ctx.topic.sequence++,
               static_cast<std::uint64_t>(
                   std::chrono::duration_cast<std::chrono::nanoseconds>(now).count()),
               static_cast<std::uint64_t>(std::max<std::int64_t>(s.source_timestamp, 0)), s.cdr});
        },
        &context);
  }
  return total;
}

void Recorder::Run(const std::function<bool()>& stop, std::chrono::milliseconds discovery_period) {
  auto next_discovery = std::chrono::steady_clock::now();
  auto next_poll = next_discovery;
  while (!stop()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_discovery) {
      Discover();
      next_discovery = now + discovery_period;
    }
    Poll();
    // A fixed period, not a wake-up per sample: the readers' histories hold what arrives
    // meanwhile, and one take of many samples costs far less than many takes of one.
    next_poll += impl_->options.poll_period;
    if (next_poll < now) next_poll = now;
    std::this_thread::sleep_until(next_poll);
  }
  Poll();
}

void Recorder::Close() {
  impl_->writer.Close();
}

std::vector<std::string> Recorder::topics() const {
  std::vector<std::string> out;
  for (const auto& t : impl_->topics)
    out.push_back(t->name);
  return out;
}

const mcap::Statistics& Recorder::statistics() const {
  return impl_->writer.statistics();
}

std::uint64_t Recorder::bytes_written() const {
  return impl_->writer.bytes_written();
}

}  // namespace ambidex::recording
