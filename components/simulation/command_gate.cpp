#include "components/simulation/command_gate.hpp"

#include <cmath>

#include "framework/common/check.hpp"

namespace ambidex::simulation {

std::string_view ToString(CommandFault fault) {
  switch (fault) {
    case CommandFault::kNone:
      return "none";
    case CommandFault::kNotFinite:
      return "not finite";
    case CommandFault::kOverLimit:
      return "over the velocity limit";
    case CommandFault::kStale:
      return "stale";
    case CommandFault::kFromTheFuture:
      return "from the future";
  }
  return "unknown";
}

CommandGate::CommandGate(Eigen::VectorXd velocity_limits, const CommandGateParams& params)
    : limits_(std::move(velocity_limits)), params_(params) {
  AMBIDEX_THROW_UNLESS(std::isfinite(params_.max_age_s) && params_.max_age_s > 0.0, InputError,
                       "CommandGateParams.max_age_s must be finite and > 0 (got {})",
                       params_.max_age_s);
  for (Eigen::Index j = 0; j < limits_.size(); ++j)
    AMBIDEX_THROW_UNLESS(limits_[j] > 0.0, InputError,
                         "CommandGate: velocity limit {} of joint {} must be > 0", limits_[j], j);
}

CommandFault CommandGate::Classify(const Eigen::VectorXd& command, double stamp_s,
                                   double now_s) const {
  if (!command.allFinite() || !std::isfinite(stamp_s)) return CommandFault::kNotFinite;
  for (Eigen::Index j = 0; j < command.size(); ++j)
    if (std::abs(command[j]) > limits_[j] * (1.0 + params_.limit_tolerance))
      return CommandFault::kOverLimit;
  if (stamp_s == 0.0) return CommandFault::kNone;
  if (stamp_s < now_s - params_.max_age_s) return CommandFault::kStale;
  if (stamp_s > now_s + params_.max_age_s) return CommandFault::kFromTheFuture;
  return CommandFault::kNone;
}

CommandFault CommandGate::Check(const Eigen::VectorXd& command, double stamp_s, double now_s) {
  const CommandFault fault = Classify(command, stamp_s, now_s);
  first_ = fault != CommandFault::kNone &&
           refused_[static_cast<int>(fault)].fetch_add(1, std::memory_order_relaxed) == 0;
  return fault;
}

}  // namespace ambidex::simulation
