#include "plugins/example/talker.hpp"

#include <chrono>

namespace example {

// Reliable and transient-local: a Listener that matches after the first messages (discovery
// takes a few ms between processes) still receives them from the writer's history.
const ambidex::component::Qos kCounterQos{ambidex::component::Reliability::kReliable,
                                          ambidex::component::Durability::kTransientLocal, 1000};

using ambidex::component::CallbackReturn;
using ambidex::component::ParamSpec;
using ambidex::component::ParamType;
using ambidex::component::Qos;

Talker::Talker(const ambidex::component::ComponentOptions& options) : Component(options) {
  {
    ParamSpec p0;
    p0.name = "rate_hz";
    p0.type = ParamType::kDouble;
    p0.default_value = 10.0;
    p0.min = 0.0;
    p0.max = 10000.0;
    p0.description = "publish rate in Hz";
    p0.read_only = true;
    p0.min_exclusive = true;
    DeclareParam(std::move(p0));
  }
  {
    ParamSpec p1;
    p1.name = "max_count";
    p1.type = ParamType::kInt;
    p1.default_value = std::int64_t{0};
    p1.min = 0.0;
    p1.description = "stop after this many messages (0: never)";
    p1.read_only = true;
    DeclareParam(std::move(p1));
  }
  {
    ParamSpec p2;
    p2.name = "wait_for_readers";
    p2.type = ParamType::kInt;
    p2.default_value = std::int64_t{0};
    p2.min = 0.0;
    p2.description = "publish only once this many readers are matched (no loss at start-up)";
    p2.read_only = true;
    DeclareParam(std::move(p2));
  }
  max_count_ = GetParam<std::uint64_t>("max_count");
  wait_for_readers_ = GetParam<std::uint32_t>("wait_for_readers");
  out_ = DeclareOutputPort<ambidex_msgs_Counter>("out", "counter", kCounterQos);
  const double rate = GetParam<double>("rate_hz");
  DeclarePeriodic(std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate)),
                  [this] { Tick(); });
}

CallbackReturn Talker::on_activate() {
  published_ = 0;
  return CallbackReturn::kSuccess;
}

void Talker::Tick() {
  if (max_count_ != 0 && published_.load() >= max_count_) return;
  if (wait_for_readers_ != 0 && out_.matched_readers() < wait_for_readers_) return;
  ambidex_msgs_Counter msg{};  // no strings or sequences: no Sample<> needed
  msg.seq = published_.load() + 1;
  msg.stamp = ambidex::msgs::ToTime(Now());
  if (out_.Publish(msg)) published_.fetch_add(1);
}

}  // namespace example
