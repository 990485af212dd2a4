#pragma once
/// @file
/// The one mapping between the planner's world model (framework/robotics/scene `scene::Scene`) and
/// the `ambidex::msgs::Scene` message on perception/scene: perception fills a message from the
/// scene it perceived, and MotionPlanning (or any other reader) turns the message back into a
/// scene. Kept in one file so that both directions agree on every convention:
///  - the message carries obstacles, ONE target object and the target's grasps per end
///    effector; the scene's other objects travel as obstacles (for a planner they are obstacles);
///  - poses are in header.frame_id; grasps are TCP poses in the object frame (as in scene files);
///  - shapes: box [x, y, z], cylinder and capsule [radius, length], sphere [radius] (metres);
///  - orientations are unit quaternions (x, y, z, w).
/// What the message does not carry (robot and eef files, start configuration) comes from a base
/// scene, normally the scene file the reader was configured with.
#include <chrono>
#include <string>
#include <string_view>

#include "framework/msgs/messages.hpp"
#include "framework/robotics/scene/scene.hpp"

namespace ambidex::conversions {

/// Fills `out` from `scene`, whose poses are in the frame `frame_id` (the scene's robot_pose is
/// not used: a perceived scene is already in the robot's frame). Reuses out's buffers.
/// @throws InputError when the scene has no objects (there is no target).
void ToSceneMessage(const scene::Scene& scene, std::string_view frame_id,
                    std::chrono::nanoseconds stamp, ambidex_msgs_Scene& out);

/// The scene described by `msg`, with robot, end-effector file, start configuration and file of
/// `base`. Obstacles and the target come from the message; the target is the only object. When
/// header.frame_id is "world" the poses are world poses and base.robot_pose is kept; any other
/// frame (the robot's base link, or "") means the poses are in the robot base frame, and
/// robot_pose becomes the identity.
/// @throws InputError naming the field ("obstacles[2].pose.orientation", "target.shape.dimensions",
///   "grasps[0].eef", ...) for an empty or duplicate name, a non-finite number, a quaternion that
///   is not of unit length (tolerance 1e-3; it is then normalized), an unknown shape kind, or
///   dimensions of the wrong count or not > 0.
scene::Scene FromSceneMessage(const ambidex_msgs_Scene& msg, const scene::Scene& base);

}  // namespace ambidex::conversions
