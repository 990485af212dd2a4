#include "components/perception/component/perception_component.hpp"

#include <spdlog/spdlog.h>

#include <cmath>
#include <span>
#include <utility>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/conversions/scene_message.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/scene/scene_loader.hpp"

namespace ambidex::perception {

using component::CallbackReturn;
using component::ParamSpec;
using component::ParamType;
using component::Qos;
using component::ReadOnlyNumber;

namespace {

std::chrono::nanoseconds PeriodOf(double rate_hz) {
  return std::chrono::nanoseconds(std::max<std::int64_t>(1, std::llround(1e9 / rate_hz)));
}

/// Runs `make`, turning its InputError into one that names the parameter.
template <class F>
auto ForParam(const char* param, const std::string& value, F&& make) {
  try {
    return make();
  } catch (const InputError& e) {
    throw InputError(fmt::format("parameter '{}' ({}): {}", param, value, e.what()));
  }
}

}  // namespace

PerceptionComponent::PerceptionComponent(const component::ComponentOptions& options)
    : Component(options) {
  DeclareParam(component::RequiredString(
      "scene", "scene file: robot, eef file (markers), robot pose, object database"));
  DeclareParam(
      ReadOnlyNumber("frame_rate_hz", 30.0, "camera frames per second", 0.0, true, 1000.0));
  DeclareParam(ReadOnlyNumber("latency_s", 0.05,
                              "observations are published this long after their frame [s]", 0.0,
                              false, 10.0));
  DeclareParam(ReadOnlyNumber("scene_rate_hz", 30.0,
                              "scene re-publication rate [Hz] (the default: every frame at 30 Hz)",
                              0.0, true, 1000.0));
  DeclareParam(ReadOnlyNumber("pixel_noise_std", 0.5, "Gaussian noise per pixel coordinate [px]",
                              0.0, false, 100.0));
  DeclareParam(ReadOnlyNumber("orientation_noise_std", 0.005,
                              "random rotation added to each perceived orientation [rad]", 0.0,
                              false, 1.0));
  DeclareParam<std::int64_t>("seed", 1, "seed of the pixel and orientation noise", true);
  DeclareParam<bool>("remember_bodies", true,
                     "report a body seen before and out of view now at its last perceived pose",
                     true);
  DeclareParam<bool>("self_occlusion", false,
                     "hide what the robot's own links (bounding spheres) cover from a camera",
                     true);
  DeclareParam<bool>("stereo_from_encoders", false,
                     "triangulate with the right camera placed by the eye encoders (a vergence "
                     "offset then scales every depth) instead of the stereo calibration",
                     true);
  DeclareParam<std::string>("left_camera_link", "eye_left_camera", "URDF link of the left camera",
                            true);
  DeclareParam<std::string>("right_camera_link", "eye_right_camera",
                            "URDF link of the right camera", true);

  DeclareInputPort<ambidex_msgs_JointState>(
      "true_joint_state", "sim/true_joint_state", Qos::Reliable(10),
      [this](const ambidex_msgs_JointState& msg) { OnJoints(msg, true); });
  DeclareInputPort<ambidex_msgs_ObjectList>(
      "true_objects", "sim/true_objects", Qos::Reliable(10),
      [this](const ambidex_msgs_ObjectList& msg) { OnObjects(msg); });
  DeclareInputPort<ambidex_msgs_JointState>(
      "joint_state", "robot/joint_state", Qos::Reliable(10),
      [this](const ambidex_msgs_JointState& msg) { OnJoints(msg, false); });
  scene_out_ = DeclareOutputPort<ambidex_msgs_Scene>("scene", "perception/scene", Qos::Latched(1));
  markers_out_ = DeclareOutputPort<ambidex_msgs_HandMarkerObservation>(
      "hand_markers", "perception/hand_markers", Qos::Reliable(10));

  frame_period_ = PeriodOf(GetParam<double>("frame_rate_hz"));
  scene_period_ = PeriodOf(GetParam<double>("scene_rate_hz"));
  // Capture first, then release: with latency 0 a frame leaves in the tick that took it.
  DeclarePeriodic(frame_period_, [this] { Capture(); });
  DeclarePeriodic(std::min(frame_period_, std::chrono::nanoseconds(1'000'000)),
                  [this] { Release(); });
}

PerceptionComponent::~PerceptionComponent() = default;

CallbackReturn PerceptionComponent::on_configure() {
  const std::string scene_file = GetParam<std::string>("scene");
  if (scene_file.empty()) {
    throw InputError(
        "parameter 'scene' is empty: perception needs the scene file (robot, eef file, objects)");
  }
  database_ = ForParam("scene", scene_file, [&] { return scene::LoadScene(scene_file); });
  tree_ = std::make_unique<const model::KinematicTree>(
      model::KinematicTree::FromUrdfFile(database_.robot.string()));
  eefs_ = std::make_unique<const model::EndEffectorSet>(
      model::EndEffectorSet::Load(database_.end_effectors.string(), *tree_));
  base_frame_ = tree_->link(0).name;

  StereoHeadParams hp;
  hp.left_camera_link = GetParam<std::string>("left_camera_link");
  hp.right_camera_link = GetParam<std::string>("right_camera_link");
  hp.pixel_noise_std = GetParam<double>("pixel_noise_std");
  hp.stereo_from_encoders = GetParam<bool>("stereo_from_encoders");
  hp.seed = static_cast<std::uint64_t>(GetParam<std::int64_t>("seed"));
  const std::string links = hp.left_camera_link + ", " + hp.right_camera_link;
  head_ = ForParam("left_camera_link/right_camera_link", links,
                   [&] { return std::make_unique<StereoHead>(*tree_, hp); });
  occlusion_.reset();
  if (GetParam<bool>("self_occlusion")) {
    occlusion_ = std::make_unique<SelfOcclusion>(*tree_);
    head_->set_occlusion(occlusion_.get());
  }
  SceneLocalizerParams lp;
  lp.orientation_noise_std = GetParam<double>("orientation_noise_std");
  localizer_ = std::make_unique<SceneLocalizer>(database_, lp);
  remember_ = GetParam<bool>("remember_bodies");
  memory_.assign(localizer_->num_bodies(), std::nullopt);

  HandMarkerTrackerParams tp;
  tp.markers.clear();
  marker_eefs_.clear();
  for (const model::EndEffector& e : eefs_->end_effectors()) {
    if (!e.marker) {
      logger().warn("end effector '{}' has no marker in {}: it is not tracked", e.name,
                    database_.end_effectors.string());
      continue;
    }
    tp.markers.push_back({e.marker->link, e.marker->offset});
    marker_eefs_.push_back(e.name);
  }
  tracker_ = std::make_unique<HandMarkerTracker>(*tree_, tp);

  const auto latency = std::chrono::nanoseconds(std::llround(GetParam<double>("latency_s") * 1e9));
  Frame prototype;
  prototype.bodies.reserve(localizer_->num_bodies());
  prototype.markers.reserve(tp.markers.size());
  queue_ = std::make_unique<DelayQueue<Frame>>(DelayQueueCapacity(latency, frame_period_), latency,
                                               prototype);
  truth_map_ = std::make_unique<model::JointMap>(*tree_);
  belief_map_ = std::make_unique<model::JointMap>(*tree_);
  q_true_ = tree_->NeutralConfiguration();
  q_believed_ = q_true_;
  have_truth_ = have_belief_ = have_objects_ = false;
  truth_error_.clear();
  belief_error_.clear();
  body_of_object_.clear();

  marker_msgs_.clear();
  for (const std::string& eef : marker_eefs_) {
    auto msg = std::make_unique<msgs::Sample<ambidex_msgs_HandMarkerObservation>>();
    msgs::SetString((*msg)->eef, eef);
    msgs::SetString((*msg)->header.frame_id, base_frame_);
    marker_msgs_.push_back(std::move(msg));
  }
  frames_captured_ = frames_skipped_ = 0;
  logger().info(
      "perceiving '{}' (target '{}', {} bodies) at {:.1f} Hz, latency {:.3f} s, {} hand markers",
      scene_file, database_.target().name, localizer_->num_bodies(),
      1e9 / static_cast<double>(frame_period_.count()), 1e-9 * static_cast<double>(latency.count()),
      marker_eefs_.size());
  return CallbackReturn::kSuccess;
}

CallbackReturn PerceptionComponent::on_activate() {
  if (queue_) queue_->Clear();
  scene_published_ = false;
  return CallbackReturn::kSuccess;
}

CallbackReturn PerceptionComponent::on_cleanup() {
  queue_.reset();
  tracker_.reset();
  localizer_.reset();
  head_.reset();
  occlusion_.reset();
  eefs_.reset();
  tree_.reset();
  return CallbackReturn::kSuccess;
}

void PerceptionComponent::OnJoints(const ambidex_msgs_JointState& msg, bool truth) {
  if (!tree_) return;
  model::JointMap& map = truth ? *truth_map_ : *belief_map_;
  Eigen::VectorXd& q = truth ? q_true_ : q_believed_;
  std::string& error = truth ? truth_error_ : belief_error_;
  const char* topic = truth ? "true_joint_state" : "joint_state";
  const auto names = std::span<const char* const>(msg.names._buffer, msg.names._length);
  std::size_t bad = 0;
  switch (map.Fill(names, msgs::View(msg.position), q, &bad)) {
    case model::JointFillStatus::kOk:
      error.clear();
      break;
    case model::JointFillStatus::kSizeMismatch:
      error = fmt::format("{}: {} names but {} positions", topic, msg.names._length,
                          msg.position._length);
      break;
    case model::JointFillStatus::kNotFinite:
      error = fmt::format("{}: position of joint '{}' is {}", topic, names[bad],
                          msg.position._buffer[bad]);
      break;
  }
  bool& have = truth ? have_truth_ : have_belief_;
  if (!have && error.empty() && map.missing() > 0) {
    logger().warn("{} does not name {} of the robot's {} joints: they stay at 0", topic,
                  map.missing(), tree_->num_dofs());
  }
  have = true;
}

void PerceptionComponent::OnObjects(const ambidex_msgs_ObjectList& msg) {
  if (!localizer_) return;
  const auto objects = msgs::View(msg.objects);
  if (body_of_object_.size() != objects.size()) body_of_object_.assign(objects.size(), -2);
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const ambidex_msgs_ObjectPose& o = objects[i];
    int& body = body_of_object_[i];
    const bool first = body == -2;
    body = localizer_->FindBody(msgs::View(o.name));
    if (first && body < 0) {
      logger().warn("true_objects: '{}' is not in the scene file; ignored", msgs::View(o.name));
    }
    if (body < 0) continue;
    const Eigen::Quaterniond q(o.pose.orientation[3], o.pose.orientation[0], o.pose.orientation[1],
                               o.pose.orientation[2]);
    const Eigen::Vector3d p(o.pose.position[0], o.pose.position[1], o.pose.position[2]);
    if (!p.allFinite() || !q.coeffs().allFinite() || q.norm() < 0.5) {
      logger().warn("true_objects: pose of '{}' is not finite; ignored", msgs::View(o.name));
      continue;
    }
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = q.normalized().toRotationMatrix();
    pose.translation() = p;
    localizer_->SetTrueWorldPose(static_cast<std::size_t>(body), pose);
  }
  have_objects_ = true;
}

void PerceptionComponent::Skip(const std::string& why) {
  // The first skip and then every 100th, so a bad stream does not flood the log.
  if (frames_skipped_ % 100 == 0) {
    logger().warn("frame skipped ({} so far): {}", frames_skipped_ + 1, why);
  }
  ++frames_skipped_;
}

void PerceptionComponent::Capture() {
  if (!queue_) return;
  if (!have_truth_ || !have_belief_) return;  // waiting for the streams: not an error
  if (!truth_error_.empty()) return Skip(truth_error_);
  if (!belief_error_.empty()) return Skip(belief_error_);
  head_->Update(q_true_, q_believed_);
  Frame& frame = queue_->Push(Now());
  if (have_objects_) {
    localizer_->Localize(*head_, frame.bodies);
  } else {
    frame.bodies.clear();
  }
  tracker_->Track(*head_, frame.markers);
  ++frames_captured_;
}

void PerceptionComponent::Release() {
  if (!queue_) return;
  const auto now = Now();
  while (queue_->Ready(now)) {
    const Frame& frame = queue_->front();
    const auto stamp = queue_->front_stamp();
    PublishMarkers(frame, stamp);
    Remember(frame);
    bool target = false;
    for (const PerceivedBody& b : frame.bodies) {
      target = target ||
               (b.kind == BodyKind::kObject && b.index == static_cast<int>(database_.target_index));
    }
    // Due with a tolerance of half a frame: frame stamps fall on the clock's ticks, so a
    // 30 Hz scene of 30 Hz frames (30 or 40 ms apart on 10 ms ticks) would otherwise skip the
    // frames that came 30 ms (< 33.3 ms) after the last one, and the execution would pair a
    // marker with an older image's target.
    if (target && (!scene_published_ || stamp - last_scene_ >= scene_period_ - frame_period_ / 2 ||
                   stamp < last_scene_)) {
      PublishScene(frame, stamp);
      scene_published_ = true;
      last_scene_ = stamp;
    }
    queue_->Pop();
  }
}

void PerceptionComponent::PublishMarkers(const Frame& frame, std::chrono::nanoseconds stamp) {
  for (std::size_t i = 0; i < frame.markers.size() && i < marker_msgs_.size(); ++i) {
    ambidex_msgs_HandMarkerObservation& m = **marker_msgs_[i];
    const MarkerObservation& o = frame.markers[i];
    m.header.stamp = msgs::ToTime(stamp);
    m.visible = o.visible;
    for (int k = 0; k < 3; ++k)
      m.position[k] = o.visible ? o.position_in_base[k] : 0.0;
    markers_out_.Publish(m);
  }
}

void PerceptionComponent::Remember(const Frame& frame) {
  if (!remember_) return;
  for (const PerceivedBody& b : frame.bodies)
    memory_[BodyIndex(b)] = b;
}

std::size_t PerceptionComponent::BodyIndex(const PerceivedBody& b) const {
  return static_cast<std::size_t>(b.index) +
         (b.kind == BodyKind::kObstacle ? database_.objects.size() : 0);
}

void PerceptionComponent::AddPerceived(const PerceivedBody& b) {
  if (b.kind == BodyKind::kObstacle) {
    scene::Obstacle o = database_.obstacles[static_cast<std::size_t>(b.index)];
    o.shape.pose = b.pose_in_base;
    perceived_.obstacles.push_back(std::move(o));
    return;
  }
  scene::Object o = database_.objects[static_cast<std::size_t>(b.index)];
  o.shape.pose = b.pose_in_base;
  if (b.index == static_cast<int>(database_.target_index)) {
    perceived_.objects.insert(perceived_.objects.begin(), std::move(o));
  } else {
    perceived_.objects.push_back(std::move(o));
  }
}

void PerceptionComponent::PublishScene(const Frame& frame, std::chrono::nanoseconds stamp) {
  // The perceived scene in the believed base frame: the database's shapes and grasps at the
  // perceived poses of the bodies in view, then of the bodies seen before (remember_bodies);
  // the target first among the objects.
  perceived_.obstacles.clear();
  perceived_.objects.clear();
  perceived_.robot_pose = Eigen::Isometry3d::Identity();
  in_frame_.assign(memory_.size(), false);
  for (const PerceivedBody& b : frame.bodies) {
    AddPerceived(b);
    if (BodyIndex(b) < in_frame_.size()) in_frame_[BodyIndex(b)] = true;
  }
  for (std::size_t i = 0; i < memory_.size(); ++i)
    if (memory_[i] && !in_frame_[i]) AddPerceived(*memory_[i]);
  perceived_.target_index = 0;
  conversions::ToSceneMessage(perceived_, base_frame_, stamp, *scene_msg_);
  scene_out_.Publish(*scene_msg_);
}

}  // namespace ambidex::perception
