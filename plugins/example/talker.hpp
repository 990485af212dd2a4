#pragma once
/// @file
/// example::Talker: the smallest useful Ambidex component, and the model for writing one.
///
/// @component
///   type: example::Talker
///   outputs:
///     out: ambidex::msgs::Counter on "counter" (reliable, keep-last 1000, transient-local)
///   params:
///     rate_hz (double, default 10, (0, 10000]): publish rate
///     max_count (int, default 0 = unlimited, >= 0): stop publishing after this many messages
///     wait_for_readers (int, default 0, >= 0): hold back until this many readers are matched
/// Publishes seq = 1, 2, 3, ... (restarting at 1 on every activation) stamped with its clock.
#include <atomic>
#include <cstdint>

#include "framework/msgs/messages.hpp"
#include "framework/runtime/component/component.hpp"

namespace example {

class Talker final : public ambidex::component::Component {
 public:
  static constexpr const char kType[] = "example::Talker";
  static constexpr const char kDescription[] =
      "publishes a counter (ambidex::msgs::Counter) at rate_hz";

  explicit Talker(const ambidex::component::ComponentOptions& options);

  /// Messages published since the last activation. Thread-safe.
  std::uint64_t published() const { return published_.load(); }

 private:
  ambidex::component::CallbackReturn on_activate() override;
  void Tick();

  ambidex::component::OutputPort<ambidex_msgs_Counter> out_;
  std::uint64_t max_count_ = 0;
  std::uint32_t wait_for_readers_ = 0;
  std::atomic<std::uint64_t> published_{0};
};

}  // namespace example
