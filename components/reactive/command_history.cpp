#include "components/reactive/command_history.hpp"

#include <algorithm>
#include <cmath>

#include "framework/common/check.hpp"

namespace ambidex::reactive {
namespace {
constexpr double kStampTolerance = 1e-6;  // [s]
}  // namespace

CommandHistory::CommandHistory(std::size_t num_dofs, std::size_t capacity)
    : stamps_(std::max<std::size_t>(capacity, 1), 0.0),
      commands_(std::max<std::size_t>(capacity, 1),
                Eigen::VectorXd::Zero(static_cast<Eigen::Index>(num_dofs))) {}

void CommandHistory::Add(double stamp, const Eigen::Ref<const Eigen::VectorXd>& command) {
  AMBIDEX_ASSERT(command.size() == commands_[0].size());
  for (std::size_t i = 0; i < size_; ++i) {
    if (std::abs(stamps_[i] - stamp) <= kStampTolerance) {
      commands_[i] = command;
      return;
    }
  }
  stamps_[next_] = stamp;
  commands_[next_] = command;
  next_ = (next_ + 1) % stamps_.size();
  size_ = std::min(size_ + 1, stamps_.size());
}

const Eigen::VectorXd* CommandHistory::InEffectAt(double start, double max_age) const {
  const Eigen::VectorXd* best = nullptr;
  double best_stamp = -INFINITY;
  for (std::size_t i = 0; i < size_; ++i) {
    const double s = stamps_[i];
    if (s <= start + kStampTolerance && s > best_stamp) {
      best_stamp = s;
      best = &commands_[i];
    }
  }
  if (best == nullptr || start - best_stamp > max_age + kStampTolerance) return nullptr;
  return best;
}

}  // namespace ambidex::reactive
