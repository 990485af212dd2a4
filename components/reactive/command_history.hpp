#pragma once
/// @file
/// The last few joint velocity commands with the time each was computed, so a joint state can be
/// paired with the command that drove the servo up to it.
///
/// Why: the servo model of the hand's inertial load (EstimateServoAcceleration) needs the command
/// that was in effect between two joint states. Taking simply the latest command received is
/// wrong whenever messages of different topics overtake each other (a graph split over processes):
/// a command computed from the joint state at t can arrive before that joint state (then the
/// interval ending at t would be replayed with a command the servo had not seen yet), or the one
/// computed at the previous sample can arrive after it. Pairing by stamp picks the command stamped
/// at or before the interval's start, and says "unknown" when it has not arrived, so the caller
/// falls back to differencing instead of replaying the wrong command.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace ambidex::reactive {

/// A fixed-capacity ring of (stamp, command) pairs. Allocation-free after construction.
class CommandHistory final {
 public:
  /// @param num_dofs size of every command
  /// @param capacity how many commands are kept (>= 1)
  explicit CommandHistory(std::size_t num_dofs = 0, std::size_t capacity = 16);

  /// Records the command computed at `stamp` [s]. Commands may arrive out of stamp order; one
  /// with the stamp of a stored one replaces it. @pre command.size() == num_dofs
  void Add(double stamp, const Eigen::Ref<const Eigen::VectorXd>& command);

  /// The command in effect from `start` on: the newest one stamped at or before `start` (within
  /// 1 us), if it is at most `max_age` older than `start`; nullptr otherwise (none has arrived for
  /// that interval yet, or the stream is stale).
  const Eigen::VectorXd* InEffectAt(double start, double max_age) const;

  /// True until the first Add() (then a caller may assume a zero command, nothing is running).
  bool empty() const { return size_ == 0; }
  void Clear() { size_ = 0; }

 private:
  std::vector<double> stamps_;
  std::vector<Eigen::VectorXd> commands_;
  std::size_t next_ = 0;  ///< slot the next new stamp goes to
  std::size_t size_ = 0;
};

}  // namespace ambidex::reactive
