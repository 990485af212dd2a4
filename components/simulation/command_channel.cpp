#include "components/simulation/command_channel.hpp"

#include "components/simulation/random_streams.hpp"

namespace ambidex::simulation {

CommandChannel::CommandChannel(std::size_t num_joints, const CommandChannelParams& params)
    : params_(params), drop_rng_(MakeStream(params.seed, RandomStream::kCommandDrop)) {
  if (params_.capacity == 0) params_.capacity = 1;
  ring_.resize(params_.capacity);
  for (Slot& slot : ring_)
    slot.command = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(num_joints));
}

void CommandChannel::Send(double now, const Eigen::VectorXd& command) {
  ++sent_;
  if (params_.drop_probability > 0.0 && uniform_(drop_rng_) < params_.drop_probability) return;
  if (size_ == ring_.size()) {  // full: the oldest command is lost
    head_ = (head_ + 1) % ring_.size();
    --size_;
  }
  Slot& slot = ring_[(head_ + size_) % ring_.size()];
  slot.due = now + params_.lag_s;
  slot.command = command;  // same size: no allocation
  ++size_;
}

bool CommandChannel::Receive(double now, Eigen::VectorXd& command) {
  bool any = false;
  // Due times are monotonic because the lag is constant and sends come in time order.
  while (size_ > 0 && ring_[head_].due <= now + 1e-12) {
    command = ring_[head_].command;
    head_ = (head_ + 1) % ring_.size();
    --size_;
    ++delivered_;
    any = true;
  }
  return any;
}

}  // namespace ambidex::simulation
