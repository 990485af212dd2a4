#pragma once
/// @file
/// Contact between the robot's collision shapes and the scene, and the objects the hands hold.
/// A touch is a penalty force (stiffness x penetration depth, from libccd's MPR) on the touching
/// link: the torque servo resists it (up to its torque limits) and it shows up in the wrist
/// wrench. Pure Eigen, no SimTK types.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "components/simulation/scene_body.hpp"
#include "framework/geometry/shape.hpp"

namespace ambidex::simulation {

/// Pose of one simulator body in the world (index = body index).
struct BodyPose {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

/// A contact force on a robot body.
struct ContactForce {
  int body = 0;
  Eigen::Vector3d point_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d force_world = Eigen::Vector3d::Zero();
};

/// A robot collision shape, fixed to a body.
struct RobotShape {
  int body = 0;
  geometry::PlacedShape shape;  ///< in the body frame
  double bounding_radius = 0.0;
};

/// The scene's rigid bodies, their contact with the robot, and grasp attachments.
class SceneContact final {
 public:
  /// @param stiffness contact stiffness [N/m]
  void Configure(std::vector<RobotShape> robot_shapes, double stiffness);

  /// @throws ambidex::InputError on a duplicate name, an empty name or a non-positive size/mass.
  void AddBody(const SceneBody& body);
  bool empty() const { return bodies_.empty(); }
  std::size_t num_bodies() const { return bodies_.size(); }
  /// A scene body as added (its pose is the last free pose; see Pose() for the current one).
  const SceneBody& body(std::size_t i) const { return bodies_.at(i).body; }
  /// Current world pose of body i given the robot body poses.
  Eigen::Isometry3d Pose(std::size_t i, const std::vector<BodyPose>& body_poses) const;
  /// The most contacts Compute() can report (one per robot shape and scene body).
  std::size_t max_contacts() const { return robot_shapes_.size() * bodies_.size(); }

  /// Contact forces for the given body poses; appends to `out` after clearing it.
  /// Allocation-free once `out` has grown to the number of contacts.
  void Compute(const std::vector<BodyPose>& body_poses, std::vector<ContactForce>& out) const;

  /// Calls f(body, com_in_body_frame, mass) for each grasped object.
  template <typename F>
  void ForEachPayload(F&& f) const {
    for (const Entry& e : bodies_) {
      if (e.attached_body >= 0)
        f(e.attached_body, Eigen::Vector3d(e.X_B_object.translation()), e.body.mass);
    }
  }

  /// World pose of a scene body given the robot body poses. @throws InputError for an unknown name.
  Eigen::Isometry3d Pose(const std::string& name, const std::vector<BodyPose>& body_poses) const;

  /// Attaches the nearest free graspable body whose surface is within max_distance of `point`.
  /// @return its name or "".
  std::string Attach(int body, const Eigen::Isometry3d& body_pose, const Eigen::Vector3d& point,
                     double max_distance);
  /// Detaches whatever `body` holds, leaving it at its current pose. @return its name or "".
  std::string Detach(int body, const Eigen::Isometry3d& body_pose);

  /// Distance from a point to a shape's surface (negative inside), shape centred on `pose`.
  static double PointDistance(const geometry::Shape& shape, const Eigen::Isometry3d& pose,
                              const Eigen::Vector3d& point);

 private:
  struct Entry {
    SceneBody body;
    double bounding_radius = 0.0;
    int attached_body = -1;
    Eigen::Isometry3d X_B_object = Eigen::Isometry3d::Identity();
  };
  std::vector<RobotShape> robot_shapes_;
  std::vector<Entry> bodies_;
  double stiffness_ = 2e4;
};

}  // namespace ambidex::simulation
