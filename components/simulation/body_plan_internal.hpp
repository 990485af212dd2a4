#pragma once
/// @file
/// Internal: the URDF turned into the list of rigid bodies the simulator builds in Simbody.
/// Fixed joints are merged into their parent body (fewer bodies, faster), except F/T sensor
/// joints, which become welds so Simbody reports their reaction. Pure Eigen: no SimTK types.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "components/simulation/simulator_params.hpp"
#include "framework/robotics/geometry/shape.hpp"

namespace ambidex::simulation::internal {

enum class MobilizerKind { kGround, kPin, kSlider, kWeld };

/// One Simbody body. Frames: P = parent body, F = joint frame in P (the URDF joint origin),
/// B = this body = the frame of its first link.
struct PlannedBody {
  std::string name;  ///< its first link (a sensor flange: "<link>#ft_flange")
  int parent = -1;   ///< index in BodyPlan::bodies; -1 for ground
  MobilizerKind kind = MobilizerKind::kGround;
  Eigen::Isometry3d X_PF = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit joint axis in F (= in B)
  int joint = -1;  ///< index in BodyPlan::joints for pins and sliders
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< in B
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about B's origin, in B
};

/// A URDF link: the body it belongs to and its frame in that body.
struct PlannedLink {
  std::string name;
  int body = 0;
  Eigen::Isometry3d X_BL = Eigen::Isometry3d::Identity();
  double subtree_mass = 0.0;                     ///< URDF mass of this link and all its descendants
  std::vector<geometry::PlacedShape> collision;  ///< in the link frame
};

/// An actuated URDF joint.
struct PlannedJoint {
  std::string name;
  int body = 0;  ///< the body it moves
  bool prismatic = false;
  double lower = 0.0, upper = 0.0, velocity = 0.0, effort = 0.0;
};

struct PlannedSensor {
  std::string name;
  std::string link;  ///< sensor frame = this link's frame = the weld's body frame
  int body = 0;      ///< the welded body (the hand)
};

struct BodyPlan {
  std::vector<PlannedBody> bodies;  ///< bodies[0] is ground; parents come before children
  std::vector<PlannedLink> links;
  std::vector<PlannedJoint> joints;
  std::vector<PlannedSensor> sensors;
  std::map<std::string, int> link_index;
};

/// Reads and plans a URDF. @throws ambidex::InputError naming the file and the element.
BodyPlan PlanBodies(const std::string& urdf_path, const SimulatorParams& params);

}  // namespace ambidex::simulation::internal
