#pragma once
/// @file
/// The path of a velocity command from the controller to the servo: optional loss and latency,
/// as a network and a joint controller bus introduce them. Fixed capacity, no allocation after
/// construction, so the 1 kHz loop can use it.
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

namespace ambidex::simulation {

/// Parameters of CommandChannel.
struct CommandChannelParams {
  double lag_s = 0.0;             ///< latency of every command [s]
  double drop_probability = 0.0;  ///< probability that a command is lost
  std::size_t capacity = 256;     ///< commands in flight; the oldest is overwritten when full
  std::uint64_t seed = 1;
};

/// A delay line of joint velocity commands. Deterministic for a seed and a send sequence.
class CommandChannel final {
 public:
  CommandChannel(std::size_t num_joints, const CommandChannelParams& params);

  /// Sends a command at time `now`; it may be dropped. Real-time safe.
  /// @pre command.size() == num_joints
  void Send(double now, const Eigen::VectorXd& command);

  /// Delivers every command due by `now`; writes the newest one into `command`.
  /// @return true if a command was delivered. Real-time safe.
  bool Receive(double now, Eigen::VectorXd& command);

  std::uint64_t sent() const { return sent_; }
  std::uint64_t delivered() const { return delivered_; }

 private:
  struct Slot {
    double due = 0.0;
    Eigen::VectorXd command;
  };
  CommandChannelParams params_;
  std::vector<Slot> ring_;
  std::size_t head_ = 0;  ///< oldest command in flight
  std::size_t size_ = 0;
  std::uint64_t sent_ = 0;
  std::uint64_t delivered_ = 0;
  std::mt19937_64 drop_rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

}  // namespace ambidex::simulation
