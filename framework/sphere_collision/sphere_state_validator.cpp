#include "framework/sphere_collision/sphere_state_validator.hpp"

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/sphere_collision/sphere_tests.hpp"

namespace ambidex::sphere_collision {

SphereStateValidator::SphereStateValidator(std::shared_ptr<const model::KinematicTree> tree,
                                           std::shared_ptr<const SphereRobotModel> robot,
                                           std::shared_ptr<const SphereWorld> world,
                                           std::vector<int> dofs, Eigen::VectorXd base,
                                           SphereStateValidatorParams params)
    : tree_(std::move(tree)),
      robot_(std::move(robot)),
      world_(std::move(world)),
      dofs_(std::move(dofs)),
      params_(params) {
  if (!tree_ || !robot_ || !world_) throw InputError("sphere validator: null tree, robot or world");
  for (int d : dofs_) {
    if (d < 0 || d >= tree_->num_dofs()) {
      throw InputError(fmt::format("sphere validator: dof index {} out of range (0..{})", d,
                                   tree_->num_dofs() - 1));
    }
  }
  if (base.size() == 0) base = tree_->NeutralConfiguration();
  if (base.size() != tree_->num_dofs()) {
    throw InputError(fmt::format("sphere validator: base configuration has {} values, the tree {}",
                                 base.size(), tree_->num_dofs()));
  }
  q_full_ = std::move(base);
  poses_.resize(static_cast<std::size_t>(tree_->num_links()), Eigen::Isometry3d::Identity());
  centers_.resize(robot_->num_spheres(), Eigen::Vector3d::Zero());
  bound_centers_.resize(robot_->links().size(), Eigen::Vector3d::Zero());
}

bool SphereStateValidator::IsValid(std::span<const double> q) {
  ++state_checks_;
  const Eigen::VectorXd& lo = tree_->lower_limits();
  const Eigen::VectorXd& hi = tree_->upper_limits();
  for (std::size_t i = 0; i < dofs_.size(); ++i) {
    const int d = dofs_[i];
    if (params_.check_limits && !(q[i] >= lo[d] && q[i] <= hi[d])) return false;
    q_full_[d] = q[i];
  }
  tree_->ForwardKinematics(q_full_, poses_);

  const std::vector<LinkSpheres>& links = robot_->links();
  const std::vector<Eigen::Vector3d>& local = robot_->local_centers();
  const double* radii = robot_->radii().data();
  for (std::size_t g = 0; g < links.size(); ++g) {
    const LinkSpheres& l = links[g];
    const Eigen::Isometry3d& pose = poses_[static_cast<std::size_t>(l.link)];
    for (std::size_t i = l.begin; i < l.end; ++i)
      centers_[i] = pose * local[i];
    bound_centers_[g] = pose * l.bound_center;
    if (world_->CollidesAny(bound_centers_[g], l.bound_radius, centers_.data() + l.begin,
                            radii + l.begin, l.end - l.begin)) {
      return false;
    }
  }
  if (!params_.self_collision) return true;
  for (const auto& [ga, gb] : robot_->self_pairs()) {
    const LinkSpheres& a = links[static_cast<std::size_t>(ga)];
    const LinkSpheres& b = links[static_cast<std::size_t>(gb)];
    if (!SphereSphere(bound_centers_[ga], a.bound_radius, bound_centers_[gb], b.bound_radius)) {
      continue;
    }
    for (std::size_t i = a.begin; i < a.end; ++i) {
      for (std::size_t j = b.begin; j < b.end; ++j) {
        if (SphereSphere(centers_[i], radii[i], centers_[j], radii[j])) return false;
      }
    }
  }
  return true;
}

void SphereStateValidator::SetWorld(std::shared_ptr<const SphereWorld> world) {
  if (!world) throw InputError("sphere validator: null world");
  world_ = std::move(world);
}

std::unique_ptr<collision::StateValidator> SphereStateValidator::Clone() const {
  return std::make_unique<SphereStateValidator>(tree_, robot_, world_, dofs_, q_full_, params_);
}

std::unique_ptr<collision::DiscreteMotionValidator> MakeEdgeValidator(
    collision::StateValidator& states, double spacing) {
  return std::make_unique<collision::DiscreteMotionValidator>(
      states, collision::DiscreteMotionValidatorParams{spacing, collision::StepMetric::kL2});
}

}  // namespace ambidex::sphere_collision
