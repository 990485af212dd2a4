#pragma once
/// @file
/// Grasps from a rule per shape, in the convention of the scene format (docs: scenes/kitchen.yaml's
/// header): a grasp is a TCP pose in the object frame whose z axis is the approach direction
/// (into the object); the TCP sits on the approach line through the object's centre (raised or
/// lowered for the high variants), a fixed distance outside the surface; at zero roll the TCP x
/// axis points down (side approaches) or down the slope (approaches from above).
///
/// Why a rule and not a list: generated scenes must not carry grasps tuned per scene. The rule
/// lays approach directions around the object (every 30 deg, in phase with a box's faces: square
/// to a face and 30 deg either side), horizontal or from above, and keeps those that come from
/// the hand's own side of the body (AllowedForHand), as a person reaching with that hand would.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "framework/robotics/geometry/shape.hpp"
#include "framework/robotics/scene/scene.hpp"

namespace ambidex::scenegen {

/// Which side of the body a hand is on (its approaches mirror the other hand's).
enum class HandSide { kLeft, kRight };

/// Settings of the grasp rule.
struct GraspRuleParams {
  double surface_offset = 0.01;  ///< TCP distance outside the surface along the approach [m]
  /// Elevations of the approach below the horizontal [deg]: 0 is a side grasp.
  std::vector<double> elevations_deg = {0.0, 40.0};
  /// Rolls about the approach axis of the horizontal centre grasps [deg], for the left hand
  /// (the right hand's are mirrored: negated).
  std::vector<double> rolls_deg = {0.0, 45.0, 90.0};
  /// Height of the "high" side grasp above the centre, as a fraction of the half height.
  double high_fraction = 0.5;
  /// The hand's side: approach azimuths (direction of travel, robot frame, 0 = straight ahead,
  /// positive to the left) in [min, max] for the left hand; mirrored for the right [deg].
  double min_azimuth_deg = -80.0;
  double max_azimuth_deg = 10.0;
};

/// The grasps of one hand on a shape placed at `object_in_robot` (the object frame in the robot's
/// base frame: the rule's hand-side test needs where the robot stands). Names are
/// "<l|r>_<side|top>_<azimuth>[_high][_roll<deg>]", azimuth in the robot frame, unique per hand.
/// Boxes and cylinders get side and top grasps; spheres and capsules side grasps.
std::vector<scene::Grasp> GraspsForShape(const geometry::Shape& shape,
                                         const Eigen::Isometry3d& object_in_robot, HandSide hand,
                                         const GraspRuleParams& params = {});

/// Half the height of a shape along its z axis (an upright object's up direction) [m].
double HalfHeight(const geometry::Shape& shape);

/// Distance from `point` (shape frame) along `direction` (unit, shape frame) to where the ray
/// leaves the shape; 0 when the point is outside. Exact for boxes, cylinders, spheres, capsules.
double ExitDistance(const geometry::Shape& shape, const Eigen::Vector3d& point,
                    const Eigen::Vector3d& direction);

}  // namespace ambidex::scenegen
