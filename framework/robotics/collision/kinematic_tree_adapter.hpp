#pragma once
/// @file
/// Builds the checker's robot-agnostic inputs from the kinematics library: a RobotCollisionModel
/// from a KinematicTree (its URDF collision primitives) plus an EndEffectorSet (disabled pairs,
/// hand links), and a ForwardKinematics callback for a planning chain. This file is the only place
/// in framework/robotics/collision that knows framework/robotics/model.
#include <cstddef>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "framework/robotics/collision/collision_checker.hpp"
#include "framework/robotics/collision/robot_collision_model.hpp"
#include "framework/robotics/collision/robot_state_validator.hpp"
#include "framework/robotics/model/chain.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::collision {

/// Every collision primitive of the tree's links, with link indices = tree link indices, and the
/// disabled pairs of `eefs` as ignored pairs (none when `eefs` is null).
RobotCollisionModel MakeRobotCollisionModel(const model::KinematicTree& tree,
                                            const model::EndEffectorSet* eefs);

/// Tree link indices of the hand links of end effector `eef`.
/// @throws ambidex::InputError when the end effector is unknown.
std::vector<std::size_t> HandLinkIndices(const model::KinematicTree& tree,
                                         const model::EndEffectorSet& eefs, std::string_view eef);

/// Lets the hand of `eef` touch world body `body` (the object it grasps): only its contact shapes
/// (EndEffector::contact_shapes, shape-level AllowShapeTouch) when the end effector names any,
/// else every shape of its hand links. `checker` must have been built on
/// MakeRobotCollisionModel(tree, ...), whose shapes keep the tree's order within each link.
/// @throws ambidex::InputError when the end effector is unknown or `body` is out of range.
void AllowHandTouch(CollisionChecker& checker, const model::KinematicTree& tree,
                    const model::EndEffectorSet& eefs, std::string_view eef, std::size_t body);

/// Links whose pose depends on a joint of `chain` (the subtree below the chain's first joint).
std::vector<std::size_t> MovingLinks(const model::KinematicTree& tree, const model::Chain& chain);

/// Motion bounds of a planning chain for clearance-based edge checks
/// (RobotStateValidatorParams::motion_bound, motion_bound.hpp). per_unit[j * num_links + l] bounds
/// how far any point of link l's collision shapes moves per unit of chain joint j in any
/// configuration. For a revolute joint it bounds the distance of those points from the joint's
/// axis: exact for a link rigid with the joint's child link; else the first movable joint's
/// distance from the axis plus the joint offsets below it (a prismatic joint at its largest
/// travel) plus the shapes' extent in the link frame (triangle inequality). 1 for a prismatic
/// joint; 0 for links the joint does not move. Infinite when a prismatic joint on the way has an
/// unbounded range. The configuration-dependent part: each chain joint's axis in its child link's
/// frame (URDF: through the child's origin) and each link's depth (how many chain joints move it).
MotionBound ChainMotionBounds(const model::KinematicTree& tree, const model::Chain& chain);

/// FK for a planning chain: q (chain-local, size chain.size()) is written into a copy of
/// `q_full` (the other joints keep those values) and the link poses are computed. When every link
/// the chain moves lies on the chain's path (an arm without the hip), only the path is recomputed;
/// the rest is computed once per output buffer. The callback copies its scratch state when the
/// validator is cloned, so clones are independent; `tree` must outlive every copy.
ForwardKinematics MakeChainForwardKinematics(const model::KinematicTree& tree,
                                             const model::Chain& chain,
                                             const Eigen::VectorXd& q_full);

}  // namespace ambidex::collision
