#include "framework/collision/robot_state_validator.hpp"

#include "framework/common/check.hpp"

namespace ambidex::collision {

RobotStateValidator::RobotStateValidator(std::size_t dof, ForwardKinematics fk,
                                         CollisionChecker checker, RobotStateValidatorParams params)
    : dof_(dof), fk_(std::move(fk)), checker_(std::move(checker)), params_(std::move(params)) {
  AMBIDEX_THROW_UNLESS(static_cast<bool>(fk_), InputError,
                       "RobotStateValidator: no forward kinematics given");
  const bool limits = !params_.lower.empty() || !params_.upper.empty();
  AMBIDEX_THROW_UNLESS(
      !limits || (params_.lower.size() == dof_ && params_.upper.size() == dof_), InputError,
      "RobotStateValidator: joint limits have sizes {} and {}, expected {} (or none)",
      params_.lower.size(), params_.upper.size(), dof_);
  for (std::size_t i = 0; i < params_.lower.size(); ++i) {
    AMBIDEX_THROW_UNLESS(params_.lower[i] <= params_.upper[i], InputError,
                         "RobotStateValidator: joint {} has lower limit {} above upper limit {}", i,
                         params_.lower[i], params_.upper[i]);
  }
  link_poses_.assign(checker_.model().num_links, Eigen::Isometry3d::Identity());
}

bool RobotStateValidator::IsValid(std::span<const double> q) {
  AMBIDEX_ASSERT(q.size() == dof_);
  ++state_checks_;
  for (std::size_t i = 0; i < params_.lower.size(); ++i) {
    if (!(q[i] >= params_.lower[i] && q[i] <= params_.upper[i])) return false;
  }
  fk_(q, link_poses_);
  return !checker_.InCollision(link_poses_);
}

void RobotStateValidator::ResetCounters() {
  state_checks_ = 0;
  checker_.ResetCounters();
}

std::unique_ptr<StateValidator> RobotStateValidator::Clone() const {
  return std::make_unique<RobotStateValidator>(*this);
}

std::unique_ptr<RobotStateValidator> RobotStateValidator::CloneWith(ForwardKinematics fk) const {
  auto copy = std::make_unique<RobotStateValidator>(*this);
  AMBIDEX_THROW_UNLESS(static_cast<bool>(fk), InputError,
                       "RobotStateValidator::CloneWith: no forward kinematics");
  copy->fk_ = std::move(fk);
  return copy;
}

}  // namespace ambidex::collision
