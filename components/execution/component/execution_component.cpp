#include "components/execution/component/execution_component.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <utility>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/msgs/pose_conversion.hpp"
#include "framework/robotics/scene/scene_loader.hpp"

namespace ambidex::execution {

using component::CallbackReturn;
using component::Qos;
using component::ReadOnlyNumber;

namespace {

std::chrono::nanoseconds PeriodOf(double rate_hz) {
  return std::chrono::nanoseconds(std::max<std::int64_t>(1, std::llround(1e9 / rate_hz)));
}

double Seconds(std::chrono::nanoseconds t) {
  return 1e-9 * static_cast<double>(t.count());
}

ambidex_msgs_ExecutionState ToMessage(ExecutionState s) {
  switch (s) {
    case ExecutionState::kIdle:
      return ambidex_msgs_EXEC_IDLE;
    case ExecutionState::kRunning:
      return ambidex_msgs_EXEC_RUNNING;
    case ExecutionState::kPaused:
      return ambidex_msgs_EXEC_PAUSED;
    case ExecutionState::kSucceeded:
      return ambidex_msgs_EXEC_SUCCEEDED;
    case ExecutionState::kFailed:
      return ambidex_msgs_EXEC_FAILED;
    case ExecutionState::kStopped:
      return ambidex_msgs_EXEC_STOPPED;
  }
  return ambidex_msgs_EXEC_FAILED;
}

bool Terminal(ExecutionState s) {
  return s == ExecutionState::kSucceeded || s == ExecutionState::kFailed ||
         s == ExecutionState::kStopped;
}

/// A usable target pose: finite, with a quaternion that can be normalized.
bool Finite(const ambidex_msgs_Pose& p) {
  return msgs::PoseIsFinite(p) && msgs::QuaternionNorm(p) > 1e-6;
}

}  // namespace

ExecutionComponent::ExecutionComponent(const component::ComponentOptions& options)
    : Component(options) {
  const PathExecutorParams d;
  DeclareParam(
      component::RequiredString("scene", "scene file: the robot URDF and end-effector file"));
  DeclareParam(ReadOnlyNumber("loop_rate_hz", 100.0, "control loop rate [Hz]", 0.0, true, 10000.0));
  DeclareParam(ReadOnlyNumber("velocity_scale", 0.4,
                              "C-space velocity limit v_c as a fraction of the URDF limits", 0.0,
                              true, 1.0));
  DeclareParam(ReadOnlyNumber("tcp_velocity_limit", 0.25,
                              "workspace velocity limit v_w of the TCP [m/s]; 0: none", 0.0,
                              false));
  DeclareParam<std::int64_t>("horizon_segments", d.follower.horizon_segments,
                             "projection horizon k [segments]", true);
  DeclareParam(ReadOnlyNumber("goal_tolerance", 3e-3,
                              "path end reached when every joint is this close [rad]", 0.0, true));
  DeclareParam(ReadOnlyNumber("position_gain", 0.5,
                              "gain on (g_next - q) / dt (< 1: the joint state lags the command)",
                              0.0, true, 1.0));
  DeclareParam(ReadOnlyNumber("stall_time_s", d.follower.stall_time_s,
                              "a joint that does not move toward an out-of-reach goal for this "
                              "long is blocked (e.g. at its hard limit) [s]; 0: never",
                              0.0, false));
  DeclareParam(ReadOnlyNumber("max_blocked_error", d.follower.max_blocked_error,
                              "a blocked joint this far from its goal fails the path [rad]", 0.0,
                              true));
  DeclareParam(ReadOnlyNumber("progress_timeout_s", d.follower.progress_timeout_s,
                              "fail when the goal does not advance for this long [s]; 0: never",
                              0.0, false));
  DeclareParam(ReadOnlyNumber("sensor_timeout_s", d.sensor_timeout_s,
                              "stop and fail without a joint state for this long [s]", 0.0, true));
  DeclareParam(ReadOnlyNumber("marker_max_age_s", d.marker_max_age_s,
                              "older marker observations are not used [s]", 0.0, true));
  DeclareParam(ReadOnlyNumber("correction_time_constant_s", d.correction_time_constant_s,
                              "low-pass time constant of the visual error [s]", 0.0, false));
  DeclareParam<std::int64_t>("settle_frames", d.settle_frames,
                             "final visual alignment: marker frames averaged at the path end "
                             "(0: off)",
                             true);
  DeclareParam(ReadOnlyNumber("settle_standard_error", d.settle_standard_error,
                              "final alignment: average past settle_frames until the standard "
                              "error of the mean is at most this [m] (0: exactly settle_frames)",
                              0.0, false));
  DeclareParam(ReadOnlyNumber("settle_timeout_s", d.settle_timeout_s,
                              "the final alignment ends after this long at the path end [s]", 0.0,
                              true));
  DeclareParam(ReadOnlyNumber("settle_tcp_tolerance", d.settle_tcp_tolerance,
                              "TCP distance to the corrected end that completes the alignment [m]",
                              0.0, true));
  DeclareParam<bool>("orientation_calibration", d.calibration.enabled,
                     "estimate the hand orientation error online from the marker frames and use "
                     "it in the hybrid hand pose when well conditioned (false: the paper's plain "
                     "hybrid pose)",
                     true);
  DeclareParam(ReadOnlyNumber("calibration_joint_offset_std", d.calibration.joint_offset_prior_std,
                              "prior std of each arm joint's encoder offset [rad]", 0.0, true));
  DeclareParam(ReadOnlyNumber("calibration_frame_rotation_std",
                              d.calibration.frame_rotation_prior_std,
                              "prior std of the vision frame's rotation error per axis (the head "
                              "chain's encoder offsets) [rad]",
                              0.0, true));
  DeclareParam(ReadOnlyNumber("calibration_max_tcp_std", 5e-4,
                              "the orientation estimate is used only when the posterior std of "
                              "its hybrid TCP correction is at most this [m] (0: no bound; the "
                              "plain hybrid pose is about 1 mm off with 5 mrad encoder offsets)",
                              0.0, false));
  DeclareParam<bool>("calibration_relative", d.calibration.relative_to_target,
                     "the orientation estimate takes each marker frame relative to the target "
                     "seen in the same image (the head's rigid error cancels while it moves; "
                     "always so with gaze: hand); false: absolute marker frames",
                     true);
  DeclareParam(ReadOnlyNumber("calibration_marker_std", d.calibration.observation_std,
                              "std of one marker frame per axis for the orientation estimate [m]",
                              0.0, true));
  DeclareParam<std::string>("left_camera_link", "eye_left_camera",
                            "the stereo rig's left camera link (as perception's): the orientation "
                            "estimate models the marker noise along the viewing ray from the rig's "
                            "centre; empty or not in the URDF: isotropic calibration_marker_std",
                            true);
  DeclareParam<std::string>("right_camera_link", "eye_right_camera",
                            "the stereo rig's right camera link (see left_camera_link)", true);
  DeclareParam<bool>("visual_correction", true,
                     "visually correct paths (paper V-E); a request may turn it off", true);
  DeclareParam(
      ReadOnlyNumber("status_idle_rate_hz", 5.0, "status rate while no path runs [Hz]", 0.0, true));
  const GazeParams gd;
  DeclareParam<std::string>("gaze", "fixed",
                            "head control while a path runs: fixed (the head is not commanded) or "
                            "hand (the neck joints keep the hand marker and the target in view)",
                            true);
  DeclareParam(ReadOnlyNumber("gaze_target_weight", 0.5,
                              "gaze point between the believed hand marker (0) and the perceived "
                              "target (1)",
                              0.0, false, 1.0));
  DeclareParam<bool>("gaze_during_alignment", false,
                     "gaze: keep tracking during the final visual alignment (false: the head "
                     "decelerates and holds still while the marker frames are averaged)",
                     true);
  DeclareParam(ReadOnlyNumber("gaze_gain", gd.gain,
                              "gaze: angular velocity per radian of pointing error [1/s]", 0.0,
                              true));
  DeclareParam(ReadOnlyNumber("gaze_velocity_scale", gd.velocity_scale,
                              "gaze: fraction of the neck joints' URDF velocity limits", 0.0, true,
                              1.0));

  DeclareParam<std::vector<std::string>>(
      "head_joints", {"neck_1_pitch", "neck_2_roll", "neck_3_yaw", "head_tilt"},
      "the joints of a head-only request (eef \"head\"), e.g. the task's search for the target; "
      "[] for none",
      true);
  DeclareInputPort<ambidex_msgs_ExecuteRequest>(
      "request", "execution/request", Qos::Reliable(10),
      [this](const ambidex_msgs_ExecuteRequest& m) { OnRequest(m); });
  DeclareInputPort<ambidex_msgs_ExecuteCancel>(
      "cancel", "execution/cancel", Qos::Reliable(10),
      [this](const ambidex_msgs_ExecuteCancel& m) { OnCancel(m); });
  DeclareInputPort<ambidex_msgs_JointState>(
      "joint_state", "robot/joint_state", Qos::Reliable(10),
      [this](const ambidex_msgs_JointState& m) { OnJoints(m); });
  DeclareInputPort<ambidex_msgs_HandMarkerObservation>(
      "hand_markers", "perception/hand_markers", Qos::Reliable(10),
      [this](const ambidex_msgs_HandMarkerObservation& m) { OnMarker(m); });
  DeclareInputPort<ambidex_msgs_Scene>("scene", "perception/scene", Qos::Latched(1),
                                       [this](const ambidex_msgs_Scene& m) { OnScene(m); });
  DeclareInputPort<ambidex_msgs_ComplianceCommand>(
      "compliance", "reactive/compliance", Qos::Reliable(10),
      [this](const ambidex_msgs_ComplianceCommand& m) { OnCompliance(m); });
  command_out_ = DeclareOutputPort<ambidex_msgs_JointVelocityCommand>(
      "joint_velocity_command", "robot/joint_velocity_command", Qos::Reliable(10));
  status_out_ = DeclareOutputPort<ambidex_msgs_ExecutionStatus>("status", "execution/status",
                                                                Qos::Reliable(10));

  const int k = static_cast<int>(GetParam<std::int64_t>("horizon_segments"));
  if (k < 1) throw InputError(fmt::format("parameter 'horizon_segments': {} is not >= 1", k));
  loop_period_ = PeriodOf(GetParam<double>("loop_rate_hz"));
  idle_status_period_ = PeriodOf(GetParam<double>("status_idle_rate_hz"));
  DeclarePeriodic(loop_period_, [this] { Loop(); });
}

ExecutionComponent::~ExecutionComponent() = default;

CallbackReturn ExecutionComponent::on_configure() {
  const std::string scene_file = GetParam<std::string>("scene");
  if (scene_file.empty()) {
    throw InputError("parameter 'scene' is empty: execution needs the robot and eef files");
  }
  scene::Scene scene;
  try {
    scene = scene::LoadScene(scene_file);
  } catch (const InputError& e) {
    throw InputError(fmt::format("parameter 'scene' ({}): {}", scene_file, e.what()));
  }
  tree_ = std::make_unique<const model::KinematicTree>(
      model::KinematicTree::FromUrdfFile(scene.robot.string()));
  eefs_ = std::make_unique<const model::EndEffectorSet>(
      model::EndEffectorSet::Load(scene.end_effectors.string(), *tree_));

  PathExecutorParams p;
  p.follower.workspace_velocity_limit = GetParam<double>("tcp_velocity_limit");
  p.follower.horizon_segments = static_cast<int>(GetParam<std::int64_t>("horizon_segments"));
  p.follower.goal_tolerance = GetParam<double>("goal_tolerance");
  p.follower.position_gain = GetParam<double>("position_gain");
  p.follower.stall_time_s = GetParam<double>("stall_time_s");
  p.follower.max_blocked_error = GetParam<double>("max_blocked_error");
  p.follower.progress_timeout_s = GetParam<double>("progress_timeout_s");
  p.sensor_timeout_s = GetParam<double>("sensor_timeout_s");
  p.marker_max_age_s = GetParam<double>("marker_max_age_s");
  p.correction_time_constant_s = GetParam<double>("correction_time_constant_s");
  const std::int64_t settle = GetParam<std::int64_t>("settle_frames");
  if (settle < 0 || settle > 100000)
    throw InputError(fmt::format("parameter 'settle_frames': {} is not in [0, 100000]", settle));
  p.settle_frames = static_cast<int>(settle);
  p.settle_standard_error = GetParam<double>("settle_standard_error");
  p.settle_timeout_s = GetParam<double>("settle_timeout_s");
  p.settle_tcp_tolerance = GetParam<double>("settle_tcp_tolerance");
  p.visual_correction = GetParam<bool>("visual_correction");
  p.calibration.enabled = GetParam<bool>("orientation_calibration");
  p.calibration.joint_offset_prior_std = GetParam<double>("calibration_joint_offset_std");
  p.calibration.observation_std = GetParam<double>("calibration_marker_std");
  p.calibration.frame_rotation_prior_std = GetParam<double>("calibration_frame_rotation_std");
  p.calibration.max_tcp_std = GetParam<double>("calibration_max_tcp_std");
  const double scale = GetParam<double>("velocity_scale");

  gaze_mode_ = ParseGazeMode(GetParam<std::string>("gaze"));
  // A moving head changes the vision frame's rigid error: relative frames cancel it.
  p.calibration.relative_to_target =
      GetParam<bool>("calibration_relative") || gaze_mode_ == GazeMode::kHand;
  gaze_target_weight_ = GetParam<double>("gaze_target_weight");
  gaze_during_alignment_ = GetParam<bool>("gaze_during_alignment");
  gaze_.reset();
  if (gaze_mode_ == GazeMode::kHand) {
    GazeParams gp;
    gp.gain = GetParam<double>("gaze_gain");
    gp.velocity_scale = GetParam<double>("gaze_velocity_scale");
    gp.left_camera_link = GetParam<std::string>("left_camera_link");
    gp.right_camera_link = GetParam<std::string>("right_camera_link");
    try {
      gaze_ = std::make_unique<GazeController>(*tree_, gp);
    } catch (const InputError& e) {
      throw InputError(fmt::format("parameter 'gaze' (hand): {}", e.what()));
    }
  }
  const int gaze_n = gaze_ ? gaze_->num_joints() : 0;
  gaze_velocity_ = Eigen::VectorXd::Zero(gaze_n);
  gaze_logged_ = "";

  arms_.clear();
  markers_.clear();
  for (const model::EndEffector& e : eefs_->end_effectors()) {
    for (bool prefix : {false, true}) {
      if (prefix && e.prefix_joints.empty()) continue;
      Arm arm;
      arm.eef = e.name;
      arm.chain = std::make_unique<model::Chain>(eefs_->MakeChain(*tree_, e.name, prefix));
      PathExecutorParams ap = p;
      ap.follower.cspace_velocity_limits = scale * arm.chain->velocity_limits();
      arm.executor = std::make_unique<PathExecutor>(*tree_, *arm.chain, e.marker, ap);
      arm.command_names = arm.chain->joint_names();
      if (gaze_) {
        for (const std::string& g : gaze_->joint_names()) {
          if (arm.chain->ColumnOfJoint(tree_->JointIndex(g)) >= 0)
            throw InputError(
                fmt::format("parameter 'gaze': gaze joint '{}' is on the chain of "
                            "end effector '{}'",
                            g, e.name));
          arm.command_names.push_back(g);
        }
      }
      if (e.marker) {
        arm.marker_link = tree_->LinkIndex(e.marker->link);
        arm.marker_offset = e.marker->offset;
      }
      arms_.push_back(std::move(arm));
    }
    if (e.marker) markers_.push_back(Marker{e.name, false, {}, {}});
  }
  AddHeadArm(p, scale);
  joint_map_ = std::make_unique<model::JointMap>(*tree_);
  q_ = tree_->NeutralConfiguration();
  poses_.assign(static_cast<std::size_t>(tree_->num_links()), Eigen::Isometry3d::Identity());
  left_camera_ = right_camera_ = -1;
  const std::string left = GetParam<std::string>("left_camera_link");
  const std::string right = GetParam<std::string>("right_camera_link");
  for (int l = 0; l < tree_->num_links(); ++l) {
    if (!left.empty() && tree_->link(l).name == left) left_camera_ = l;
    if (!right.empty() && tree_->link(l).name == right) right_camera_ = l;
  }
  have_joints_ = false;
  target_.reset();
  targets_.fill(StampedTarget{});
  next_target_ = 0;
  active_ = nullptr;
  command_names_of_ = nullptr;  // the chains are new: the cached names are stale
  status_names_set_ = false;
  terminal_sent_ = true;
  last_loop_ = std::chrono::nanoseconds(-1);
  int max_joints = 0;
  for (const Arm& a : arms_)
    max_joints = std::max(max_joints, a.chain->size());
  chain_q_.resize(max_joints);
  velocity_.resize(max_joints);
  offset_.resize(max_joints);
  command_.resize(max_joints + gaze_n);
  logger().info(
      "executing {} chains of '{}' at {:.0f} Hz, v_c = {} x URDF limits, v_w = {} m/s, gaze {}",
      arms_.size(), scene.robot.string(), 1e9 / static_cast<double>(loop_period_.count()), scale,
      p.follower.workspace_velocity_limit, gaze_ ? "hand" : "fixed");
  return CallbackReturn::kSuccess;
}

CallbackReturn ExecutionComponent::on_deactivate() {
  if (active_ != nullptr && !Terminal(active_->executor->status().state)) {
    active_->executor->Cancel("execution deactivated");
    velocity_.head(active_->chain->size()).setZero();
    gaze_velocity_.setZero();
    PublishCommand(velocity_);
  }
  return CallbackReturn::kSuccess;
}

CallbackReturn ExecutionComponent::on_cleanup() {
  active_ = nullptr;
  arms_.clear();
  joint_map_.reset();
  eefs_.reset();
  tree_.reset();
  return CallbackReturn::kSuccess;
}

void ExecutionComponent::AddHeadArm(const PathExecutorParams& params, double velocity_scale) {
  const auto joints = GetParam<std::vector<std::string>>("head_joints");
  if (joints.empty()) return;
  if (eefs_->Find(kHeadEef) != nullptr)
    throw InputError(
        fmt::format("parameter 'head_joints': the end-effector file already has an "
                    "end effector called '{}'",
                    kHeadEef));
  Arm arm;
  arm.eef = kHeadEef;
  arm.head = true;
  try {
    const int last = tree_->JointIndex(joints.back());
    const std::string& tip = tree_->link(tree_->joint(last).child_link).name;
    arm.chain = std::make_unique<model::Chain>(model::Chain::FromJoints(*tree_, joints, tip));
  } catch (const InputError& e) {
    throw InputError(fmt::format("parameter 'head_joints': {}", e.what()));
  }
  PathExecutorParams hp = params;
  hp.visual_correction = false;
  hp.follower.cspace_velocity_limits = velocity_scale * arm.chain->velocity_limits();
  arm.executor = std::make_unique<PathExecutor>(*tree_, *arm.chain, std::nullopt, hp);
  arm.command_names = arm.chain->joint_names();
  arms_.push_back(std::move(arm));
}

ExecutionComponent::Arm* ExecutionComponent::FindArm(std::string_view eef,
                                                     const std::vector<std::string>& names) {
  for (Arm& a : arms_)
    if (a.eef == eef && a.chain->joint_names() == names) return &a;
  return nullptr;
}

void ExecutionComponent::Reject(std::uint64_t id, const std::string& reason) {
  logger().error("execute request {} rejected: {}", id, reason);
  ambidex_msgs_ExecutionStatus& m = *status_msg_;
  m.header.stamp = msgs::ToTime(Now());
  m.id = id;
  m.state = ambidex_msgs_EXEC_FAILED;
  msgs::SetString(m.reason, reason);
  m.progress = 0.0;
  m.segment = 0;
  SetStatusNames(m, nullptr);
  msgs::Assign(m.temporary_goal, std::span<const double>());
  msgs::Assign(m.cspace_delta, std::span<const double>());
  msgs::Assign(m.command, std::span<const double>());
  for (double& v : m.visual_error)
    v = 0.0;
  m.visual_correction_active = false;
  status_out_.Publish(m);
}

void ExecutionComponent::OnRequest(const ambidex_msgs_ExecuteRequest& msg) {
  if (!tree_) return;
  const std::string eef(msgs::View(msg.eef));
  const std::vector<std::string> names = msgs::ToStrings(msg.path.names);
  Arm* arm = FindArm(eef, names);
  if (arm == nullptr) {
    Reject(msg.id, fmt::format("path.names ({} joints) are not the chain of end effector '{}' "
                               "(with or without its prefix joints)",
                               names.size(), eef));
    return;
  }
  const auto flat = msgs::View(msg.path.waypoints);
  const std::size_t n = names.size();
  if (msg.path.waypoint_count == 0 || flat.size() != n * msg.path.waypoint_count) {
    Reject(msg.id, fmt::format("path.waypoints has {} values, expected waypoint_count ({}) x {} "
                               "joints",
                               flat.size(), msg.path.waypoint_count, n));
    return;
  }
  if (msg.has_planned_target && !Finite(msg.planned_target)) {
    Reject(msg.id, "planned_target is not a finite pose with a unit quaternion");
    return;
  }
  std::vector<Eigen::VectorXd> waypoints(msg.path.waypoint_count);
  for (std::size_t w = 0; w < waypoints.size(); ++w)
    waypoints[w] = Eigen::Map<const Eigen::VectorXd>(flat.data() + w * n, static_cast<int>(n));

  // Stop whatever runs on another chain before taking the new path.
  if (active_ != nullptr && active_ != arm && !Terminal(active_->executor->status().state)) {
    active_->executor->Cancel("superseded by request " + std::to_string(msg.id));
    velocity_.head(active_->chain->size()).setZero();
    gaze_velocity_.setZero();
    PublishCommand(velocity_);
  }
  active_ = arm;
  active_id_ = msg.id;
  compliance_enabled_ = msg.compliance;
  stop_reason_.clear();
  terminal_sent_ = false;
  last_loop_ = std::chrono::nanoseconds(-1);
  // The virtual target of V-E is the pose the path was planned for; a request that does not name
  // it gets the latest perceived one.
  const std::optional<Eigen::Isometry3d> planned =
      msg.has_planned_target ? std::optional(msgs::ToIsometry(msg.planned_target)) : target_;
  const bool correct = msg.visual_correction && planned.has_value();
  if (msg.visual_correction && !planned) {
    logger().warn("request {}: no perceived target yet, executing without visual correction",
                  msg.id);
  }
  if (!arm->executor->StartPath(waypoints, correct ? planned : std::nullopt, correct)) {
    logger().error("execute request {} rejected: {}", msg.id, arm->executor->status().reason);
    PublishStatus(arm->executor->status());
    terminal_sent_ = true;
    return;
  }
  logger().info("request {}: {} waypoints on '{}' ({} joints), visual correction {}, compliance {}",
                msg.id, waypoints.size(), eef, n, correct ? "on" : "off",
                msg.compliance ? "on" : "off");
}

void ExecutionComponent::OnCancel(const ambidex_msgs_ExecuteCancel& msg) {
  if (active_ == nullptr || msg.id != active_id_) return;
  if (Terminal(active_->executor->status().state)) return;
  active_->executor->Cancel("cancelled");
  velocity_.head(active_->chain->size()).setZero();
  gaze_velocity_.setZero();
  PublishCommand(velocity_);
  PublishStatus(active_->executor->status());
  terminal_sent_ = true;
}

void ExecutionComponent::OnJoints(const ambidex_msgs_JointState& msg) {
  if (!joint_map_) return;
  const auto names = std::span<const char* const>(msg.names._buffer, msg.names._length);
  std::size_t bad = 0;
  switch (joint_map_->Fill(names, msgs::View(msg.position), q_, &bad)) {
    case model::JointFillStatus::kOk:
      have_joints_ = true;
      joints_time_ = Now();
      return;
    case model::JointFillStatus::kSizeMismatch:
      logger().warn("joint state dropped: {} names but {} positions", msg.names._length,
                    msg.position._length);
      return;
    case model::JointFillStatus::kNotFinite:
      logger().warn("joint state dropped: position of '{}' is not finite",
                    bad < names.size() ? names[bad] : "?");
      return;
  }
}

void ExecutionComponent::OnMarker(const ambidex_msgs_HandMarkerObservation& msg) {
  const std::string_view eef = msgs::View(msg.eef);
  for (Marker& m : markers_) {
    if (m.eef != eef) continue;
    const bool finite = std::isfinite(msg.position[0]) && std::isfinite(msg.position[1]) &&
                        std::isfinite(msg.position[2]);
    if (msg.visible && !finite) {
      logger().warn("hand marker of '{}' dropped: position is not finite", m.eef);
      return;
    }
    m.valid = true;
    m.sample.visible = msg.visible;
    m.sample.position_in_base = Eigen::Vector3d(msg.position[0], msg.position[1], msg.position[2]);
    m.stamp = msgs::FromTime(msg.header.stamp);
    return;
  }
}

void ExecutionComponent::OnScene(const ambidex_msgs_Scene& msg) {
  if (!Finite(msg.target.pose)) {
    logger().warn("perceived scene dropped: the target pose is not finite");
    return;
  }
  target_ = msgs::ToIsometry(msg.target.pose);
  StampedTarget& t = targets_[static_cast<std::size_t>(next_target_)];
  t.stamp = msgs::FromTime(msg.header.stamp);
  t.pose = *target_;
  next_target_ = (next_target_ + 1) % kTargetHistory;
}

void ExecutionComponent::OnCompliance(const ambidex_msgs_ComplianceCommand& msg) {
  if (active_ == nullptr || !compliance_enabled_) return;
  if (msgs::View(msg.eef) != active_->eef) return;
  const int n = active_->chain->size();
  auto offset = offset_.head(n);
  offset.setZero();
  const auto names = std::span<const char* const>(msg.names._buffer, msg.names._length);
  const auto values = msgs::View(msg.velocity_offset);
  if (names.size() != values.size()) {
    logger().warn("compliance command dropped: {} names but {} offsets", names.size(),
                  values.size());
    return;
  }
  const auto& chain_names = active_->chain->joint_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!std::isfinite(values[i])) {
      logger().warn("compliance command dropped: offset of '{}' is not finite", names[i]);
      return;
    }
    for (int c = 0; c < n; ++c)
      if (chain_names[static_cast<std::size_t>(c)] == names[i]) offset[c] = values[i];
  }
  ComplianceMode mode = ComplianceMode::kIdle;
  if (msg.mode == ambidex_msgs_COMPLIANCE_YIELD) mode = ComplianceMode::kYield;
  if (msg.mode == ambidex_msgs_COMPLIANCE_STOP) mode = ComplianceMode::kStop;
  if (mode == ComplianceMode::kStop && stop_reason_.empty()) {
    const Eigen::Vector3d f(msg.force[0], msg.force[1], msg.force[2]);
    stop_reason_ = fmt::format("collision force (filtered |F| {:.1f} N)", f.norm());
  }
  active_->executor->SetCompliance(mode, offset);
}

void ExecutionComponent::Loop() {
  const auto now = Now();
  if (active_ == nullptr || (Terminal(active_->executor->status().state) && terminal_sent_)) {
    if (now - last_status_ >= idle_status_period_) {
      last_status_ = now;
      if (active_ != nullptr) {
        PublishStatus(active_->executor->status());
      } else {
        PublishStatus(ExecutorStatus{});
      }
    }
    return;
  }
  if (last_loop_.count() < 0) {  // the first loop of a path measures no time yet
    last_loop_ = now;
    return;
  }
  const double dt = Seconds(now - last_loop_);
  if (dt <= 0.0) return;
  last_loop_ = now;

  PathExecutor& ex = *active_->executor;
  const model::Chain& chain = *active_->chain;
  const int n = chain.size();
  ExecutorInputs inputs;
  inputs.joint_state_age_s = have_joints_ ? Seconds(now - joints_time_) : 1e9;
  tree_->ForwardKinematics(q_, poses_);
  inputs.root_in_base = poses_[static_cast<std::size_t>(chain.root_link())];
  for (const Marker& m : markers_) {
    if (m.eef != active_->eef || !m.valid) continue;
    MarkerSample s = m.sample;
    s.age_s = std::max(0.0, Seconds(now - m.stamp));
    if (left_camera_ >= 0 && right_camera_ >= 0) {
      s.viewpoint_in_base = 0.5 * (poses_[static_cast<std::size_t>(left_camera_)].translation() +
                                   poses_[static_cast<std::size_t>(right_camera_)].translation());
    }
    inputs.target_in_base = target_;
    // The target of the same image, when that frame showed it.
    for (const StampedTarget& t : targets_) {
      if (t.stamp != m.stamp) continue;
      s.target_in_frame = t.pose.translation();
      inputs.target_in_base = t.pose;
    }
    inputs.marker = s;
  }
  if (!inputs.marker) inputs.target_in_base = target_;
  chain.Gather(q_, chain_q_.head(n));
  auto velocity = velocity_.head(n);
  const ExecutorStatus& status = ex.Update(dt, chain_q_.head(n), inputs, velocity);
  Gaze(dt, status);
  PublishCommand(velocity_);
  PublishStatus(status);
  last_status_ = now;
  if (Terminal(status.state)) {
    terminal_sent_ = true;
    if (status.state == ExecutionState::kSucceeded) {
      logger().info(
          "request {} succeeded; hand orientation estimate {} ({} marker frames, {} rejected, "
          "std ratio {:.2f}, TCP std {:.2f} mm)",
          active_id_, status.calibrated_orientation ? "used" : "not used",
          status.calibration_frames, status.calibration_rejected, status.calibration_std_ratio,
          1e3 * status.calibration_tcp_std);
    } else {
      logger().warn("request {} {}: {}", active_id_, ToString(status.state), status.reason);
    }
  }
}

void ExecutionComponent::Gaze(double dt, const ExecutorStatus& status) {
  if (!gaze_) return;
  gaze_velocity_.setZero();
  if (Terminal(status.state) || active_ == nullptr || active_->head || !have_joints_) {
    gaze_->Reset();
    return;
  }
  if (status.settling && !gaze_during_alignment_) {
    gaze_->Hold(dt, gaze_velocity_);
    return;
  }
  // The gaze point from believed quantities only: the hand marker by FK of the encoders (it
  // exists out of view too) and the perceived target.
  Eigen::Vector3d point = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  if (active_->marker_link >= 0) {
    point = poses_[static_cast<std::size_t>(active_->marker_link)] * active_->marker_offset;
  } else {
    point = poses_[static_cast<std::size_t>(active_->chain->tip_link())].translation();
  }
  if (target_) point += gaze_target_weight_ * (target_->translation() - point);
  if (gaze_->Update(dt, q_, point, gaze_velocity_) == GazeResult::kRejected) {
    if (gaze_->reason() != gaze_logged_) {
      logger().warn("gaze: input rejected, head not commanded: {}", gaze_->reason());
      gaze_logged_ = gaze_->reason();
    }
  } else {
    gaze_logged_ = "";
  }
}

void ExecutionComponent::PublishCommand(const Eigen::VectorXd& velocity) {
  if (active_ == nullptr) return;
  const int n = active_->chain->size();
  const int g = active_->head ? 0 : static_cast<int>(gaze_velocity_.size());
  ambidex_msgs_JointVelocityCommand& m = *command_msg_;
  m.header.stamp = msgs::ToTime(Now());
  if (command_names_of_ != active_->chain.get()) {
    msgs::Assign(m.names, active_->command_names);
    command_names_of_ = active_->chain.get();
  }
  command_.head(n) = velocity.head(n);
  command_.segment(n, g) = gaze_velocity_;
  msgs::Assign(m.velocity,
               std::span<const double>(command_.data(), static_cast<std::size_t>(n + g)));
  command_out_.Publish(m);
}

void ExecutionComponent::SetStatusNames(ambidex_msgs_ExecutionStatus& m,
                                        const model::Chain* chain) {
  if (status_names_set_ && status_names_of_ == chain) return;
  if (chain != nullptr) {
    msgs::Assign(m.names, chain->joint_names());
  } else {
    msgs::Assign(m.names, std::vector<std::string>());
  }
  status_names_of_ = chain;
  status_names_set_ = true;
}

void ExecutionComponent::PublishStatus(const ExecutorStatus& s) {
  ambidex_msgs_ExecutionStatus& m = *status_msg_;
  m.header.stamp = msgs::ToTime(Now());
  m.id = active_ != nullptr ? active_id_ : 0;
  m.state = ToMessage(s.state);
  // The executor's collision stop, with the force the reactive layer stopped on.
  const std::string& reason =
      s.state == ExecutionState::kStopped && s.reason == "collision force" && !stop_reason_.empty()
          ? stop_reason_
          : s.reason;
  if (msgs::View(m.reason) != reason) msgs::SetString(m.reason, reason);
  m.progress = s.progress;
  m.segment = static_cast<std::uint32_t>(std::max(0, s.segment));
  SetStatusNames(m, active_ != nullptr ? active_->chain.get() : nullptr);
  auto span_of = [](const Eigen::VectorXd& v) {
    return std::span<const double>(v.data(), static_cast<std::size_t>(v.size()));
  };
  msgs::Assign(m.temporary_goal, span_of(s.temporary_goal));
  msgs::Assign(m.cspace_delta, span_of(s.cspace_delta));
  msgs::Assign(m.command, span_of(s.command));
  for (int i = 0; i < 3; ++i)
    m.visual_error[i] = s.visual_error[i];
  m.visual_correction_active = s.visual_correction_active;
  status_out_.Publish(m);
}

}  // namespace ambidex::execution
