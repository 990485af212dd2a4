#pragma once
/// @file
/// faults::LossyJointStates: a proxy on the joint-state stream for fault tests. It forwards the
/// samples of `in` to `out`, dropping each with a probability and holding back the samples of
/// periodic bursts by a delay, so a controller that reads `out` sees lost and late joint states
/// as on a congested link. Seeded: the same seed drops the same samples of the same stream.
///
/// @component
///   type: faults::LossyJointStates
///   inputs:
///     in: ambidex::msgs::JointState on "robot/joint_state" (reliable, keep-last 10)
///   outputs:
///     out: ambidex::msgs::JointState on "robot/joint_state_lossy" (reliable, keep-last 10)
///     status: ambidex::msgs::ComponentStatus on "faults/status" (reliable, transient-local)
///   params:
///     drop_probability (double, default 0.1, [0, 1]): chance that a sample is dropped
///     delay_s (double, default 0.1, [0, 10]): how long the samples of a burst are held [s]
///     burst_every_s (double, default 2, (0, 1e6]): a burst starts every this many seconds
///     burst_length_s (double, default 0.3, [0, 1e6]): how long a burst lasts [s]
///     seed (int, default 1, >= 0)
/// What it did (samples seen, dropped, delayed, bursts) goes to `status` after every burst and
/// at deactivation, with the component's name: the demo's summary keeps it under "faults".
#include <array>
#include <cstdint>
#include <random>

#include "framework/msgs/messages.hpp"
#include "framework/runtime/component/component.hpp"

namespace faults {

class LossyJointStates final : public ambidex::component::Component {
 public:
  static constexpr const char kType[] = "faults::LossyJointStates";
  static constexpr const char kDescription[] =
      "forwards joint states with seeded drops and delayed bursts (fault tests)";

  explicit LossyJointStates(const ambidex::component::ComponentOptions& options);

 private:
  ambidex::component::CallbackReturn on_activate() override;
  ambidex::component::CallbackReturn on_deactivate() override;
  void OnSample(const ambidex_msgs_JointState& sample);
  void Release();
  void Report();
  bool InBurst(double t) const;

  struct Held {
    ambidex::msgs::Sample<ambidex_msgs_JointState> sample;
    double release_s = 0.0;
  };
  static constexpr std::size_t kCapacity = 512;

  ambidex::component::OutputPort<ambidex_msgs_JointState> out_;
  ambidex::component::OutputPort<ambidex_msgs_ComponentStatus> status_;
  ambidex::msgs::Sample<ambidex_msgs_ComponentStatus> status_msg_;
  std::array<Held, kCapacity> held_;  // a FIFO ring: [head_, head_ + count_)
  std::size_t head_ = 0, count_ = 0;
  std::mt19937_64 random_;
  double drop_probability_, delay_s_, burst_every_s_, burst_length_s_;
  std::uint64_t seen_ = 0, dropped_ = 0, delayed_ = 0, bursts_ = 0;
  bool was_in_burst_ = false;
};

}  // namespace faults
