#include "plugins/example/talker.hpp"

#include <chrono>

#include "plugins/example/counter_qos.hpp"

namespace example {

using ambidex::component::CallbackReturn;
using ambidex::component::ReadOnlyInteger;
using ambidex::component::ReadOnlyNumber;

Talker::Talker(const ambidex::component::ComponentOptions& options) : Component(options) {
  DeclareParam(ReadOnlyNumber("rate_hz", 10.0, "publish rate in Hz", 0.0, true, 10000.0));
  DeclareParam(ReadOnlyInteger("max_count", 0, "stop after this many messages (0: never)", 0));
  DeclareParam(ReadOnlyInteger("wait_for_readers", 0,
                               "publish only once this many readers are matched (no loss at "
                               "start-up)",
                               0));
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
