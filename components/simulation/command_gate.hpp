#pragma once
/// @file
/// The check a velocity command passes before it reaches the servo. A command from the network
/// may be corrupt, beyond what the joints can do, or late; such a command must never move the
/// robot, so the gate refuses it whole (the servo then stops, as for a lost command) and says why
/// once per kind, counting the rest. DDS-free and allocation-free, for the 1 kHz command path.
#include <array>
#include <atomic>
#include <cstdint>
#include <string_view>

#include <Eigen/Core>

namespace ambidex::simulation {

/// Why a command was refused (kNone: it was not).
enum class CommandFault { kNone, kNotFinite, kOverLimit, kStale, kFromTheFuture };
inline constexpr int kCommandFaultKinds = 5;

/// "not finite", "over the velocity limit", "stale", "from the future" (or "none").
std::string_view ToString(CommandFault fault);

/// Parameters of CommandGate.
struct CommandGateParams {
  /// A stamped command older than this, or stamped this far ahead of the clock, is refused [s].
  double max_age_s = 0.5;
  /// Slack over a joint's velocity limit, relative to the limit (rounding in a controller).
  double limit_tolerance = 1e-6;
};

/// Refuses commands that are not finite, exceed a joint's velocity limit, or are stamped too far
/// from the simulation clock. A command with a zero stamp is taken as sent on arrival (the
/// watchdog still stops the arm when commands stop).
class CommandGate final {
 public:
  /// @param velocity_limits per joint [rad/s or m/s], in the command's joint order.
  /// @throws InputError when a limit is not positive or max_age_s is not positive and finite.
  CommandGate(Eigen::VectorXd velocity_limits, const CommandGateParams& params);

  /// The fault of `command` (full, in joint order) stamped `stamp_s` (0: unstamped) arriving at
  /// clock time `now_s`, counted; kNone when it may go to the servo. Real-time safe.
  CommandFault Check(const Eigen::VectorXd& command, double stamp_s, double now_s);

  /// Commands refused for `fault` so far (safe to read from another thread).
  std::uint64_t refused(CommandFault fault) const {
    return refused_[static_cast<int>(fault)].load(std::memory_order_relaxed);
  }
  /// Whether the last Check() refused the first command of its kind (the one to log).
  bool first_of_its_kind() const { return first_; }

 private:
  CommandFault Classify(const Eigen::VectorXd& command, double stamp_s, double now_s) const;

  Eigen::VectorXd limits_;
  CommandGateParams params_;
  std::array<std::atomic<std::uint64_t>, kCommandFaultKinds> refused_{};
  bool first_ = false;
};

}  // namespace ambidex::simulation
