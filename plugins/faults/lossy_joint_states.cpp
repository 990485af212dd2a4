#include "plugins/faults/lossy_joint_states.hpp"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

namespace faults {

using ambidex::component::CallbackReturn;
using ambidex::component::ParamSpec;
using ambidex::component::Qos;
using ambidex::component::ReadOnlyNumber;
namespace msgs = ambidex::msgs;

namespace {

double Seconds(std::chrono::nanoseconds t) {
  return 1e-9 * static_cast<double>(t.count());
}

// A deep copy that reuses the destination's buffers once they are large enough.
void Copy(const ambidex_msgs_JointState& from, msgs::Sample<ambidex_msgs_JointState>& to) {
  to->header.stamp = from.header.stamp;
  if (msgs::View(to->header.frame_id) != msgs::View(from.header.frame_id))
    msgs::SetString(to->header.frame_id, msgs::View(from.header.frame_id));
  msgs::Assign(to->names, from.names);
  msgs::Assign(to->position, msgs::View(from.position));
  msgs::Assign(to->velocity, msgs::View(from.velocity));
  msgs::Assign(to->effort, msgs::View(from.effort));
}

}  // namespace

LossyJointStates::LossyJointStates(const ambidex::component::ComponentOptions& options)
    : Component(options) {
  DeclareParam(
      ReadOnlyNumber("drop_probability", 0.1, "chance that a sample is dropped", 0.0, false, 1.0));
  DeclareParam(ReadOnlyNumber("delay_s", 0.1, "how long the samples of a burst are held [s]", 0.0,
                              false, 10.0));
  DeclareParam(ReadOnlyNumber("burst_every_s", 2.0, "a burst starts every this many seconds", 0.0,
                              true, 1e6));
  DeclareParam(
      ReadOnlyNumber("burst_length_s", 0.3, "how long a burst lasts [s]", 0.0, false, 1e6));
  ParamSpec seed;
  seed.name = "seed";
  seed.type = ambidex::component::ParamType::kInt;
  seed.default_value = std::int64_t{1};
  seed.min = 0.0;
  seed.description = "seed of the drops";
  seed.read_only = true;
  DeclareParam(std::move(seed));
  drop_probability_ = GetParam<double>("drop_probability");
  delay_s_ = GetParam<double>("delay_s");
  burst_every_s_ = GetParam<double>("burst_every_s");
  burst_length_s_ = GetParam<double>("burst_length_s");
  random_.seed(GetParam<std::uint64_t>("seed"));
  out_ = DeclareOutputPort<ambidex_msgs_JointState>("out", "robot/joint_state_lossy",
                                                    Qos::Reliable(10));
  status_ =
      DeclareOutputPort<ambidex_msgs_ComponentStatus>("status", "faults/status", Qos::Latched(10));
  DeclareInputPort<ambidex_msgs_JointState>(
      "in", "robot/joint_state", Qos::Reliable(10),
      [this](const ambidex_msgs_JointState& m) { OnSample(m); });
  DeclarePeriodic(std::chrono::milliseconds(1), [this] { Release(); });
}

CallbackReturn LossyJointStates::on_activate() {
  head_ = count_ = 0;
  seen_ = dropped_ = delayed_ = bursts_ = 0;
  was_in_burst_ = false;
  return CallbackReturn::kSuccess;
}

CallbackReturn LossyJointStates::on_deactivate() {
  Report();
  return CallbackReturn::kSuccess;
}

bool LossyJointStates::InBurst(double t) const {
  if (burst_length_s_ <= 0.0 || t < burst_every_s_) return false;
  return std::fmod(t, burst_every_s_) < burst_length_s_;
}

void LossyJointStates::OnSample(const ambidex_msgs_JointState& sample) {
  ++seen_;
  const double now = Seconds(Now());
  const bool burst = InBurst(now);
  if (burst && !was_in_burst_) ++bursts_;
  if (!burst && was_in_burst_) Report();
  was_in_burst_ = burst;
  if (std::uniform_real_distribution<double>(0.0, 1.0)(random_) < drop_probability_) {
    ++dropped_;
    return;
  }
  if (!burst && count_ == 0) {
    out_.Publish(sample);
    return;
  }
  if (count_ == kCapacity) {  // a full queue loses its oldest sample
    head_ = (head_ + 1) % kCapacity;
    --count_;
    ++dropped_;
  }
  Held& h = held_[(head_ + count_) % kCapacity];
  Copy(sample, h.sample);
  h.release_s = burst ? now + delay_s_ : now;  // after a burst: in order, behind the held ones
  if (burst) ++delayed_;
  ++count_;
  Release();
}

void LossyJointStates::Release() {
  const double now = Seconds(Now());
  while (count_ > 0 && held_[head_].release_s <= now) {
    out_.Publish(*held_[head_].sample);
    head_ = (head_ + 1) % kCapacity;
    --count_;
  }
}

void LossyJointStates::Report() {
  status_msg_->header.stamp = msgs::ToTime(Now());
  msgs::SetString(status_msg_->name, name());
  msgs::SetString(status_msg_->type_name, kType);
  msgs::SetString(status_msg_->state, "active");
  msgs::SetString(status_msg_->message,
                  fmt::format("joint states: {} seen, {} dropped, {} delayed by {} s in {} bursts",
                              seen_, dropped_, delayed_, delay_s_, bursts_));
  status_.Publish(*status_msg_);
}

}  // namespace faults
