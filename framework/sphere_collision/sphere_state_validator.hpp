#pragma once
/// @file
/// collision::StateValidator on the sphere model: forward kinematics of the tree into a
/// preallocated pose buffer, the robot's spheres moved into the world, then robot-vs-world
/// (link bounding sphere first, then the link's spheres) and self-collision (link pair bounding
/// spheres first, then sphere pairs). No allocation in IsValid. Robot-agnostic: the planning
/// joints are any subset of the tree's dofs (an end effector's chain); the other joints stay at
/// a base configuration.
///
/// Edges: MakeEdgeValidator() returns the collision layer's DiscreteMotionValidator on this
/// validator at a joint-space L2 spacing (default 1/32 rad, MotionBenchMaker / VAMP), which
/// checks states in bisection order.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framework/collision/discrete_motion_validator.hpp"
#include "framework/collision/validator.hpp"
#include "framework/model/kinematic_tree.hpp"
#include "framework/sphere_collision/sphere_robot_model.hpp"
#include "framework/sphere_collision/sphere_world.hpp"

namespace ambidex::sphere_collision {

/// The default edge spacing: 1/32 rad of joint-space L2 length.
inline constexpr double kDefaultEdgeSpacing = 1.0 / 32.0;

/// Settings of a SphereStateValidator.
struct SphereStateValidatorParams {
  bool check_limits = true;    ///< reject states outside the tree's joint limits
  bool self_collision = true;  ///< check the model's self-collision pairs
};

/// Validity of configurations of `dofs` against a SphereWorld. Not thread-safe (scratch
/// buffers); Clone() one per thread.
class SphereStateValidator final : public collision::StateValidator {
 public:
  /// @param tree the robot; @param robot its sphere model; @param world the obstacles (all
  ///   shared, immutable).
  /// @param dofs tree configuration index of each planning joint, in the validator's order.
  /// @param base full configuration (tree.num_dofs()) for the joints not in `dofs`; empty: the
  ///   tree's neutral configuration.
  /// @throws ambidex::InputError if a dof index is out of range or `base` has the wrong size.
  SphereStateValidator(std::shared_ptr<const model::KinematicTree> tree,
                       std::shared_ptr<const SphereRobotModel> robot,
                       std::shared_ptr<const SphereWorld> world, std::vector<int> dofs,
                       Eigen::VectorXd base = {}, SphereStateValidatorParams params = {});

  bool IsValid(std::span<const double> q) override;
  std::size_t dof() const override { return dofs_.size(); }
  std::uint64_t state_checks() const override { return state_checks_; }
  void ResetCounters() override { state_checks_ = 0; }
  std::unique_ptr<collision::StateValidator> Clone() const override;

  /// Replaces the obstacles (so one validator, and the planners bound to it, serve a whole
  /// problem set). Not real-time safe. @throws ambidex::InputError if `world` is null.
  void SetWorld(std::shared_ptr<const SphereWorld> world);

  /// World centres of the robot's spheres for the last IsValid call (for tests and tools).
  const std::vector<Eigen::Vector3d>& world_centers() const { return centers_; }
  const SphereRobotModel& robot() const { return *robot_; }
  const SphereWorld& world() const { return *world_; }

 private:
  std::shared_ptr<const model::KinematicTree> tree_;
  std::shared_ptr<const SphereRobotModel> robot_;
  std::shared_ptr<const SphereWorld> world_;
  std::vector<int> dofs_;
  SphereStateValidatorParams params_;
  Eigen::VectorXd q_full_;
  std::vector<Eigen::Isometry3d> poses_;
  std::vector<Eigen::Vector3d> centers_;
  std::vector<Eigen::Vector3d> bound_centers_;
  std::uint64_t state_checks_ = 0;
};

/// An edge validator on `states` at a joint-space L2 spacing of `spacing` (bisection order).
/// @throws ambidex::InputError if spacing is not > 0.
std::unique_ptr<collision::DiscreteMotionValidator> MakeEdgeValidator(
    collision::StateValidator& states, double spacing = kDefaultEdgeSpacing);

}  // namespace ambidex::sphere_collision
