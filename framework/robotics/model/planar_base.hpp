#pragma once
/// @file
/// A robot's holonomic base, declared beside its fixed-base URDF, as MoveIt's SRDF declares a
/// planar virtual joint: the `platform:` block of an *.eef.yaml (ARMAR-III's platform, paper
/// section III: far objects need "the joints responsible for moving the robot around").
///
/// The model expands it into three one-dof joints above the URDF's root: `x` and `y`
/// (prismatic, along the parent frame's x and y, REP-103) and `yaw` (revolute about z), under a
/// new root link, the parent frame (`odom`, REP-105). With all three at 0 the parent frame is the
/// URDF's root, so a scene given in base_link is given in odom at the start. The fixed-base
/// tree stays what FromUrdfFile() reads; a tree with the base is asked for explicitly.
///
///   platform:
///     parent_frame: odom
///     x:   {joint: platform_x,   lower: -2.5, upper: 2.5, velocity: 1.0}   # m, m/s
///     y:   {joint: platform_y,   lower: -5.0, upper: 5.0, velocity: 1.0}
///     yaw: {joint: platform_yaw, lower: -6.2832, upper: 6.2832, velocity: 1.0}  # rad, rad/s
#include <array>
#include <optional>
#include <string>

#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::model {

struct PlanarBase {
  /// One of the three joints.
  struct Axis {
    std::string joint;
    JointLimits limits;  ///< lower < upper, velocity > 0, all finite
  };
  std::string parent_frame = "odom";
  Axis x, y, yaw;

  /// The joint names, x, y, yaw: the order of their dofs in a tree with the base.
  std::array<std::string, 3> joints() const { return {x.joint, y.joint, yaw.joint}; }
};

/// The `platform:` block of the end-effector file `eef_path`, or nullopt when it has none.
/// @throws InputError "file:line:col: ..." on a malformed block (a missing or unknown key, a
///   number that is not finite, lower >= upper, a velocity <= 0, a joint named twice).
std::optional<PlanarBase> ReadPlanarBase(const std::string& eef_path);

/// The URDF document `xml` with `base` above its root link: a root link named
/// `base.parent_frame`, the x, y and yaw joints with their limits, and two links between them
/// (`<joint>_link`, massless, without geometry). Everything of `xml` is kept as it is, so its
/// line numbers stay those of the file.
/// @throws InputError naming `source` when `xml` is no URDF, has no single root, or already has
///   a link or joint of one of the new names.
std::string WithPlanarBase(const std::string& xml, const std::string& source,
                           const PlanarBase& base);

/// Reads the URDF file `urdf_path` with `base` above its root (WithPlanarBase).
/// @throws InputError as KinematicTree::FromUrdfFile() and WithPlanarBase().
KinematicTree LoadWithPlanarBase(const std::string& urdf_path, const PlanarBase& base);

}  // namespace ambidex::model
