#pragma once
/// @file
/// Contact between the robot's collision shapes and the scene, and the objects the hands hold.
/// A touch is a penalty force (stiffness x penetration depth, from libccd's MPR) on the touching
/// link: the torque servo resists it (up to its torque limits) and it shows up in the wrist
/// wrench. Pure Eigen, no SimTK types.
///
/// The contact model, as the tests pin it down:
/// - Obstacles never move: a hand pressing into one feels the full penalty force (a collision).
/// - Free objects are fixed too unless pushing is on (ObjectPush::enabled). Then they rest on a
///   support with Coulomb friction: while the robot's horizontal push on an object is below
///   friction x mass x g nothing moves and the robot feels the penalty force; beyond it the
///   object slides (translation only, horizontally, quasi-statically: no velocity of its own),
///   once per servo tick, just far enough that the robot feels friction x mass x g. So a hand
///   that brushes its target on the final approach moves it by about the overlap and reads a
///   few newtons (0.5 x 0.5 kg x g = 2.5 N), the expected grasp contact, not a collision.
/// - Grasped objects ride on their hand and touch nothing (their weight loads the hand).
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "components/simulation/scene_body.hpp"
#include "framework/robotics/geometry/shape.hpp"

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

/// When a robot shape touches the scene: always, or only while its body's hand is open / closed
/// (SceneContact::SetClosed; hand_contact.hpp).
enum class ShapePhase { kAlways, kOpen, kClosed };

/// A robot collision shape, fixed to a body.
struct RobotShape {
  int body = 0;
  geometry::PlacedShape shape;  ///< in the body frame
  double bounding_radius = 0.0;
  ShapePhase phase = ShapePhase::kAlways;
  bool active = true;  ///< set by Configure() and SetClosed() from the phase
};

/// Whether and how the robot pushes free (graspable, not held) objects over their support.
struct ObjectPush {
  bool enabled = false;
  double friction = 0.5;  ///< Coulomb coefficient between an object and its support
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  ///< the support is normal to it [m/s^2]
};

/// The scene's rigid bodies, their contact with the robot, and grasp attachments.
class SceneContact final {
 public:
  /// @param stiffness contact stiffness [N/m]
  /// @param push how free objects react to the robot (default: they are fixed)
  void Configure(std::vector<RobotShape> robot_shapes, double stiffness, ObjectPush push = {});

  /// Opens or closes the hand on `body`: its kOpen shapes touch the scene while it is open (the
  /// state after Configure()), its kClosed shapes while it is closed. Allocation-free.
  void SetClosed(int body, bool closed);
  /// Whether SetClosed() last closed the hand on `body` (false before any call).
  bool closed(int body) const;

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

  /// Slides the free objects the robot pushes harder than their friction (see the file comment);
  /// nothing when pushing is off. Called once per servo tick, before Compute(). Allocation-free.
  /// @return how far the objects moved in total [m]
  double Advance(const std::vector<BodyPose>& body_poses);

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
  std::vector<int> closed_bodies_;  ///< bodies whose hand is closed (a few at most)
  std::vector<Entry> bodies_;
  double stiffness_ = 2e4;
  ObjectPush push_;
};

}  // namespace ambidex::simulation
