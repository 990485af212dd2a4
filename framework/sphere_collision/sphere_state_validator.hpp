#pragma once
/// @file
/// collision::StateValidator on the sphere model: forward kinematics of the tree into a
/// preallocated pose buffer, the robot's spheres moved into the world, then robot-vs-world
/// (link bounding sphere first, then the link's spheres) and self-collision (link pair bounding
/// spheres first, then sphere pairs). No allocation in IsValid. Robot-agnostic: the planning
/// joints are any subset of the tree's dofs (an end effector's chain); the other joints stay at
/// a base configuration.
///
/// Speed: sphere centres and radii are kept as structure of arrays, and every obstacle is tested
/// against all spheres of a link in one branch-free loop (the compiler vectorises it), with the
/// link's bounding sphere as broad phase.
///
/// Clearance (collision::ClearanceValidator): a point of link l moves at most
/// sum_i reach(l, i) |dq_i| per unit of a joint motion dq, where reach(l, i) bounds the distance
/// of the link's sphere centres from joint i (the sum of the fixed joint offsets between them,
/// configuration independent; 1 for a prismatic joint). FreeRadius divides each link's distance
/// to the obstacles (and each self pair's distance by the pair's two bounds) by that rate, so the
/// edge validator can skip states that this bound proves free.
///
/// Edges: MakeEdgeValidator() returns the collision layer's DiscreteMotionValidator on this
/// validator at a joint-space L2 spacing (default 1/32 rad, MotionBenchMaker / VAMP), which
/// checks states in bisection order (plain: the clearance skip is opt-in, see
/// DiscreteMotionValidatorParams::use_clearance; on these cluttered scenes it does not pay).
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
class SphereStateValidator final : public collision::ClearanceValidator {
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
  double FreeRadius(std::span<const double> q, std::span<const double> d, double cap) override;

  /// Replaces the obstacles (so one validator, and the planners bound to it, serve a whole
  /// problem set). Not real-time safe. @throws ambidex::InputError if `world` is null.
  void SetWorld(std::shared_ptr<const SphereWorld> world);

  /// World centres of the robot's spheres for the last IsValid call (for tests and tools; copies).
  std::vector<Eigen::Vector3d> world_centers() const;
  /// The motion bound reach(link group, planning joint) described above (m, or 1 for a
  /// prismatic joint); 0 when the joint does not move the link.
  double reach(std::size_t link_group, std::size_t joint) const {
    return reach_[link_group * dofs_.size() + joint];
  }
  const SphereRobotModel& robot() const { return *robot_; }
  const SphereWorld& world() const { return *world_; }

 private:
  std::shared_ptr<const model::KinematicTree> tree_;
  std::shared_ptr<const SphereRobotModel> robot_;
  std::shared_ptr<const SphereWorld> world_;
  std::vector<int> dofs_;
  SphereStateValidatorParams params_;
  template <bool kClearance>
  double Evaluate(std::span<const double> q, std::span<const double> d, double cap);
  template <bool kClearance>
  double LinkVsWorld(std::size_t g, double cap) const;
  void ComputeReach();

  Eigen::VectorXd q_full_;
  std::vector<Eigen::Isometry3d> poses_;
  // Structure of arrays: local centres, radii and world centres of every sphere.
  std::vector<double> lx_, ly_, lz_, r_;
  std::vector<double> wx_, wy_, wz_;
  std::vector<Eigen::Vector3d> bound_centers_;
  std::vector<double> reach_;  // link groups x planning joints
  std::vector<double> rates_;  // per link group, for the current FreeRadius direction
  bool clearance_ok_ = true;   // false: reach is unbounded (an unlimited prismatic joint)
  std::uint64_t state_checks_ = 0;
};

/// An edge validator on `states` at a joint-space L2 spacing of `spacing` (bisection order).
/// @throws ambidex::InputError if spacing is not > 0.
std::unique_ptr<collision::DiscreteMotionValidator> MakeEdgeValidator(
    collision::StateValidator& states, double spacing = kDefaultEdgeSpacing);

}  // namespace ambidex::sphere_collision
