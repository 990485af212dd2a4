#pragma once
/// @file
/// recording::Playback: a recording played into a graph as its clock driver, so that a lock-step
/// runtime (RuntimeOptions::lock_step) replays the recorded inputs of the other components step by
/// step, as the simulation and the perception once sent them.
///
/// @component
///   type: recording::Playback
///   outputs:
///     clock: ambidex::msgs::Clock on "clock" (best effort, keep-last 1): the recorded clock
///       (only with publish_clock)
///     and one writer per recorded topic of `topics`, with the channel's type and QoS
///   params:
///     file (string, required): the MCAP recording (docs/recording.md)
///     topics (string[]): the recorded topics to publish
///     publish_clock (bool, default true): be the clock driver (the simulation's place)
///     stand_in_readers (string[]): recorded topics to read and drop, standing in for the readers
///       the recorded run had there (the simulation's commands, which the task waits to match)
///     period_s (double, default 1e-4, > 0): period of the steps: wall clock for the driver (a
///       lock-step runtime runs a late step as soon as the graph is quiescent); simulated time
///       with use_sim_time
///
/// The recording is cut into steps at its clock messages; a step holds the messages of `topics`
/// that the writers sent (by publish time) between its clock message and the next. The driver
/// (publish_clock) publishes, per call, the next step's clock message and then its messages: what
/// the simulation sent in its own step. An instance with publish_clock false and use_sim_time
/// publishes, per call, the messages of every step whose clock is not later than its clock: what
/// a component sent from its own simulated-time timer (the perception, after the step's samples
/// were handled), in the same phase of the step. After the last step nothing more is published
/// and finished() is true. Bad input (a missing file, a topic not in the recording, a message that
/// is not valid CDR) fails configure with the file's name.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "framework/msgs/messages.hpp"
#include "framework/runtime/component/component.hpp"
#include "framework/runtime/transport/subscriber.hpp"

namespace ambidex::recording {

class PlaybackComponent final : public component::Component {
 public:
  static constexpr const char kType[] = "recording::Playback";
  static constexpr const char kDescription[] =
      "plays a recording into a lock-step graph as its clock driver, step by recorded step";

  explicit PlaybackComponent(const component::ComponentOptions& options);
  ~PlaybackComponent() override;

  /// Every step has been published. Thread-safe.
  bool finished() const { return finished_.load(); }

 private:
  component::CallbackReturn on_configure() override;
  component::CallbackReturn on_cleanup() override;
  void Step();

  struct Script;
  void PublishStep(std::size_t step);

  bool publish_clock_ = true;
  std::vector<std::unique_ptr<transport::ReaderBase>> stand_ins_;
  component::OutputPort<ambidex_msgs_Clock> clock_out_;
  std::unique_ptr<Script> script_;
  std::atomic<bool> finished_{false};
};

}  // namespace ambidex::recording
