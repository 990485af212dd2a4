#pragma once
/// @file
/// perception::Perception: the DDS adapter around the simulated stereo head (StereoHead,
/// SceneLocalizer, HandMarkerTracker stay DDS-free). It is the robot's eyes in the simulation:
/// the cameras physically see the TRUE world (sim/true_joint_state, sim/true_objects), the robot
/// places what it sees through its BELIEF of its head (robot/joint_state), so the perceived scene
/// and the hand markers carry the head's encoder errors exactly as on ARMAR-III.
///
/// @component
///   type: perception::Perception
///   inputs:
///     true_joint_state: ambidex::msgs::JointState on "sim/true_joint_state" (reliable, depth 10)
///     true_objects: ambidex::msgs::ObjectList on "sim/true_objects" (reliable, depth 10): world
///       poses of the scene's bodies by name (bodies the scene file does not have are ignored)
///     joint_state: ambidex::msgs::JointState on "robot/joint_state" (reliable, depth 10)
///   outputs:
///     scene: ambidex::msgs::Scene on "perception/scene" (reliable, transient-local, depth 1):
///       the visible obstacles (and non-target objects) and the target with its grasps per end
///       effector from the scene file, poses in the believed base link (frame_id = the URDF's
///       root link); first as soon as a frame shows the target, then at scene_rate_hz while it
///       stays in view. Bodies out of the field of view are reported where they were last seen
///       (remember_bodies), bodies never seen are not.
///     hand_markers: ambidex::msgs::HandMarkerObservation on "perception/hand_markers"
///       (reliable, depth 10): per camera frame one sample per end effector with a marker
///       (model::EndEffector::marker), position in the believed base link, visible = false
///       (position zero) when out of view
///   params (all read-only):
///     scene (string, required): scene file (docs/scene-format.md); gives the robot URDF, the
///       eef file (hand markers), the robot's pose in the world and the object database
///       (shapes, grasps, which object is the target),
///     frame_rate_hz (double, 30, (0, 1000]): camera frames per second of the component clock,
///     latency_s (double, 0.05, [0, 10]): each frame's observations are published this long after
///       the frame (stamp = the frame's capture time),
///     scene_rate_hz (double, 30, (0, 1000]): re-publication rate of the scene; the default
///       sends every frame at the default frame rate, so the final alignment averages a new
///       target sample with each marker frame (docs/decisions/014-scene-with-every-frame.md);
///       a scene is due half a frame early, so at scene_rate_hz >= frame_rate_hz every frame
///       that shows the target sends it, with the frame's stamp (the execution pairs each
///       marker frame with the target of the same image),
///     pixel_noise_std (double, 0.5, >= 0) [px], orientation_noise_std (double, 0.005, >= 0)
///       [rad], seed (int, 1): the noise stream,
///     remember_bodies (bool, true): a body seen in an earlier frame and out of view now is
///       reported at its last perceived pose (the head looks at the target, and clutter beside
///       it may be out of view when the plan is made),
///     self_occlusion (bool, false): drop what the robot's own links hide from a camera
///       (SelfOcclusion: ray vs link bounding spheres, conservative),
///     stereo_from_encoders (bool, false): triangulate with the right camera placed by the eye
///       encoders instead of the stereo calibration (StereoHeadParams::stereo_from_encoders),
///     left_camera_link / right_camera_link (string, eye_left_camera / eye_right_camera).
/// Use use_sim_time: true with the simulation, so frames follow simulated time.
///
/// A frame is captured at each frame period from the latest true joints, belief and object
/// poses; a frame is skipped (and logged) until both joint states have arrived, or while the
/// latest one holds a NaN/inf for a joint of the robot. Frames wait in a preallocated
/// DelayQueue and are published when their stamp + latency_s is reached.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "components/perception/delay_queue.hpp"
#include "components/perception/hand_marker_tracker.hpp"
#include "components/perception/scene_localizer.hpp"
#include "components/perception/self_occlusion.hpp"
#include "framework/msgs/messages.hpp"
#include "framework/robotics/model/joint_map.hpp"
#include "framework/robotics/scene/scene.hpp"
#include "framework/runtime/component/component.hpp"

namespace ambidex::model {
class EndEffectorSet;
}

namespace ambidex::perception {

class PerceptionComponent final : public component::Component {
 public:
  static constexpr const char kType[] = "perception::Perception";
  static constexpr const char kDescription[] =
      "Simulated stereo vision: true joints/objects and the robot's belief in; the perceived "
      "scene (believed base frame) and hand marker observations out";

  /// @throws InputError naming the parameter when a value is out of range.
  explicit PerceptionComponent(const component::ComponentOptions& options);
  ~PerceptionComponent() override;

  /// Frames captured and frames skipped (no data yet, NaN joints) since configure.
  std::uint64_t frames_captured() const { return frames_captured_; }
  std::uint64_t frames_skipped() const { return frames_skipped_; }

  /// The observations of one camera frame.
  struct Frame {
    std::vector<PerceivedBody> bodies;
    std::vector<MarkerObservation> markers;
  };

 private:
  component::CallbackReturn on_configure() override;
  component::CallbackReturn on_activate() override;
  component::CallbackReturn on_cleanup() override;
  void OnJoints(const ambidex_msgs_JointState& msg, bool truth);
  void OnObjects(const ambidex_msgs_ObjectList& msg);
  void Capture();
  void Release();
  void PublishMarkers(const Frame& frame, std::chrono::nanoseconds stamp);
  void PublishScene(const Frame& frame, std::chrono::nanoseconds stamp);
  /// Keeps the frame's bodies as the last perceived pose of each (remember_bodies).
  void Remember(const Frame& frame);
  /// The localizer's index of a perceived body (objects, then obstacles).
  std::size_t BodyIndex(const PerceivedBody& b) const;
  /// Adds a perceived body to perceived_ (the target first among the objects).
  void AddPerceived(const PerceivedBody& b);
  void Skip(const std::string& why);

  std::chrono::nanoseconds frame_period_{0};
  std::chrono::nanoseconds scene_period_{0};

  // Built at configure.
  scene::Scene database_;  ///< the scene file: object database, robot pose
  std::unique_ptr<const model::KinematicTree> tree_;
  std::unique_ptr<const model::EndEffectorSet> eefs_;
  std::unique_ptr<SelfOcclusion> occlusion_;  ///< when self_occlusion is on
  std::unique_ptr<StereoHead> head_;
  std::unique_ptr<SceneLocalizer> localizer_;
  std::unique_ptr<HandMarkerTracker> tracker_;
  std::unique_ptr<DelayQueue<Frame>> queue_;
  std::unique_ptr<model::JointMap> truth_map_, belief_map_;
  std::vector<std::string> marker_eefs_;  ///< eef of each tracker marker
  std::string base_frame_;                ///< the URDF's root link
  std::vector<int> body_of_object_;       ///< ObjectList index -> localizer body (-1: unknown)

  // Latest inputs.
  Eigen::VectorXd q_true_, q_believed_;
  bool have_truth_ = false, have_belief_ = false, have_objects_ = false;
  std::string truth_error_, belief_error_;  ///< why the latest sample is unusable ("" if fine)

  // Output state.
  bool scene_published_ = false;
  std::chrono::nanoseconds last_scene_{0};
  std::uint64_t frames_captured_ = 0;
  std::uint64_t frames_skipped_ = 0;
  scene::Scene perceived_;
  bool remember_ = true;
  std::vector<std::optional<PerceivedBody>> memory_;  ///< per localizer body: last seen
  std::vector<bool> in_frame_;                        ///< scratch of PublishScene
  component::OutputPort<ambidex_msgs_Scene> scene_out_;
  component::OutputPort<ambidex_msgs_HandMarkerObservation> markers_out_;
  msgs::Sample<ambidex_msgs_Scene> scene_msg_;
  std::vector<std::unique_ptr<msgs::Sample<ambidex_msgs_HandMarkerObservation>>> marker_msgs_;
};

}  // namespace ambidex::perception
