#include "components/reactive/component/reactive_component.hpp"

#include "components/reactive/servo_acceleration.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <string_view>

#include "framework/common/check.hpp"
#include "framework/robotics/scene/scene_loader.hpp"

namespace ambidex::reactive {

using component::CallbackReturn;
using component::ParamSpec;
using component::ParamType;
using component::Qos;
using component::ReadOnlyNumber;

namespace {
constexpr const char* kSides[2] = {"left", "right"};

bool SameNames(const dds_sequence_string& seq, const std::vector<std::string>& names) {
  if (seq._length != names.size()) return false;
  for (std::uint32_t i = 0; i < seq._length; ++i) {
    if (msgs::View(seq._buffer[i]) != names[i]) return false;
  }
  return true;
}

double Seconds(const ambidex_msgs_Time& t) {
  return std::chrono::duration<double>(msgs::FromTime(t)).count();
}
/// The inverse of Seconds (exact for stamps of whole nanoseconds below 10^6 s).
ambidex_msgs_Time StampOf(double seconds) {
  return msgs::ToTime(std::chrono::nanoseconds(std::llround(seconds * 1e9)));
}
}  // namespace

ReactiveComponent::ReactiveComponent(const component::ComponentOptions& options)
    : Component(options) {
  const ComplianceParams d;
  DeclareParam(component::RequiredString("scene", "scene file: robot, end effectors, robot pose"));
  DeclareParam(ReadOnlyNumber("force_deadband", d.force_deadband,
                              "external force ignored below [N]", 0.0, false));
  DeclareParam(ReadOnlyNumber("torque_deadband", d.torque_deadband,
                              "external torque ignored below [Nm]", 0.0, false));
  ParamSpec cutoff =
      ReadOnlyNumber("filter_cutoff_hz", d.filter_cutoff_hz,
                     "low-pass cutoff on the external wrench [Hz]; 0: off", 0.0, false);
  DeclareParam(cutoff);
  DeclareParam(ReadOnlyNumber("sustain_s", d.sustain_s, "a push must last this long to yield [s]",
                              0.0, false));
  DeclareParam(
      ReadOnlyNumber("force_gain", d.force_gain, "compliant speed per N [m/s/N]", 0.0, false));
  DeclareParam(ReadOnlyNumber("torque_gain", d.torque_gain, "compliant turn rate per Nm [rad/s/Nm]",
                              0.0, false));
  DeclareParam(ReadOnlyNumber("max_linear_speed", d.max_linear_speed, "compliant speed cap [m/s]",
                              0.0, false));
  DeclareParam(ReadOnlyNumber("max_angular_speed", d.max_angular_speed,
                              "compliant turn cap [rad/s]", 0.0, false));
  DeclareParam(ReadOnlyNumber("max_joint_velocity", d.default_max_joint_velocity,
                              "offset limit per joint (capped at its own limit) [rad/s]", 0.0,
                              false));
  DeclareParam(ReadOnlyNumber("damping", d.damping, "damped pseudoinverse lambda", 0.0, true));
  DeclareParam(ReadOnlyNumber("transpose_gain", d.transpose_gain, "gain of the transpose mapping",
                              0.0, false));
  DeclareParam(
      ReadOnlyNumber("collision_force", d.collision_force, "stop above this force [N]", 0.0, true));
  DeclareParam(ReadOnlyNumber("collision_torque", d.collision_torque, "stop above this torque [Nm]",
                              0.0, true));
  ParamSpec rate = ReadOnlyNumber("collision_force_rate", d.collision_force_rate,
                                  "stop when the force changes faster [N/s]; 0: off", 0.0, false);
  DeclareParam(rate);
  DeclareParam<bool>("compensate_inertia", d.compensate_inertia,
                     "subtract the hand's inertial load from the joint velocities", true);
  DeclareParam<std::string>("reference", "sensor",
                            "where the wrench acts: sensor (the wrist) or tcp", true);
  DeclareParam<std::string>("mapping", "pseudoinverse",
                            "twist to joints: pseudoinverse or transpose", true);
  DeclareParam(ReadOnlyNumber("held_object_mass", 0.5, "mass of a held object [kg]", 0.0, false));
  DeclareParam<std::string>("inertia_model", "servo",
                            "joint accelerations for the inertial load: servo or difference", true);
  DeclareParam(ReadOnlyNumber("servo_max_acceleration", 10.0,
                              "the joint servo's acceleration limit "
                              "[rad/s^2]",
                              0.0, true));
  DeclareParam(ReadOnlyNumber("servo_period_s", 0.001, "the joint servo's tick [s]", 0.0, true));
  DeclareParam(ReadOnlyNumber("command_max_age_s", 0.005,
                              "servo model: a command stamped longer than this before a joint "
                              "state interval starts is presumed superseded by one still in "
                              "flight, and that interval's load is differenced instead [s]",
                              0.0, false));
  DeclareParam(ReadOnlyNumber("joint_state_wait_s", 0.2,
                              "how long a wrench waits for the joint state of its stamp before "
                              "it is paired with the newest one, without the inertial load (the "
                              "execution's sensor_timeout_s) [s]",
                              0.0, false));

  compliance_out_ = DeclareOutputPort<ambidex_msgs_ComplianceCommand>(
      "compliance", "reactive/compliance", Qos::Reliable(10));
  DeclareInputPort<ambidex_msgs_Wrench>(
      "wrench_left", "robot/wrench_left", Qos::Reliable(10),
      [this](const ambidex_msgs_Wrench& msg) { OnWrench(0, msg); });
  DeclareInputPort<ambidex_msgs_Wrench>(
      "wrench_right", "robot/wrench_right", Qos::Reliable(10),
      [this](const ambidex_msgs_Wrench& msg) { OnWrench(1, msg); });
  DeclareInputPort<ambidex_msgs_JointState>(
      "joint_state", "robot/joint_state", Qos::Reliable(10),
      [this](const ambidex_msgs_JointState& msg) { OnJointState(msg); });
  DeclareInputPort<ambidex_msgs_ExecutionStatus>(
      "status", "execution/status", Qos::Reliable(10),
      [this](const ambidex_msgs_ExecutionStatus& msg) { OnStatus(msg); });
  DeclareInputPort<ambidex_msgs_HandState>(
      "hand_state", "robot/hand_state", Qos::Reliable(10),
      [this](const ambidex_msgs_HandState& msg) { OnHandState(msg); });
}

ReactiveComponent::~ReactiveComponent() = default;

ComplianceParams ReactiveComponent::ReadParams() const {
  ComplianceParams p;
  p.force_deadband = GetParam<double>("force_deadband");
  p.torque_deadband = GetParam<double>("torque_deadband");
  p.filter_cutoff_hz = GetParam<double>("filter_cutoff_hz");
  p.sustain_s = GetParam<double>("sustain_s");
  p.force_gain = GetParam<double>("force_gain");
  p.torque_gain = GetParam<double>("torque_gain");
  p.max_linear_speed = GetParam<double>("max_linear_speed");
  p.max_angular_speed = GetParam<double>("max_angular_speed");
  p.default_max_joint_velocity = GetParam<double>("max_joint_velocity");
  p.damping = GetParam<double>("damping");
  p.transpose_gain = GetParam<double>("transpose_gain");
  p.collision_force = GetParam<double>("collision_force");
  p.collision_torque = GetParam<double>("collision_torque");
  p.collision_force_rate = GetParam<double>("collision_force_rate");
  p.compensate_inertia = GetParam<bool>("compensate_inertia");
  const std::string reference = GetParam<std::string>("reference");
  AMBIDEX_THROW_UNLESS(reference == "sensor" || reference == "tcp", InputError,
                       "component '{}': parameter 'reference' = \"{}\": use \"sensor\" or \"tcp\"",
                       name(), reference);
  p.reference = reference == "tcp" ? WrenchReference::kTcp : WrenchReference::kSensor;
  const std::string mapping = GetParam<std::string>("mapping");
  AMBIDEX_THROW_UNLESS(mapping == "pseudoinverse" || mapping == "transpose", InputError,
                       "component '{}': parameter 'mapping' = \"{}\": use \"pseudoinverse\" or "
                       "\"transpose\"",
                       name(), mapping);
  p.mapping =
      mapping == "transpose" ? JointMapping::kTranspose : JointMapping::kDampedPseudoinverse;
  return p;
}

CallbackReturn ReactiveComponent::on_configure() {
  const std::string scene_file = GetParam<std::string>("scene");
  AMBIDEX_THROW_UNLESS(!scene_file.empty(), InputError,
                       "component '{}': parameter 'scene' is required (the robot, its end "
                       "effectors and its pose)",
                       name());
  params_ = ReadParams();
  held_object_mass_ = GetParam<double>("held_object_mass");
  const std::string inertia = GetParam<std::string>("inertia_model");
  AMBIDEX_THROW_UNLESS(inertia == "servo" || inertia == "difference", InputError,
                       "component '{}': parameter 'inertia_model' = \"{}\": use \"servo\" or "
                       "\"difference\"",
                       name(), inertia);
  servo_model_ = inertia == "servo";
  servo_max_acceleration_ = GetParam<double>("servo_max_acceleration");
  servo_period_s_ = GetParam<double>("servo_period_s");
  command_max_age_s_ = GetParam<double>("command_max_age_s");
  const double joint_state_wait_s = GetParam<double>("joint_state_wait_s");
  const scene::Scene scene = scene::LoadScene(scene_file);
  tree_ = std::make_unique<model::KinematicTree>(
      model::KinematicTree::FromUrdfFile(scene.robot.string()));
  eefs_ = std::make_unique<model::EndEffectorSet>(
      model::EndEffectorSet::Load(scene.end_effectors.string(), *tree_));
  params_.gravity_base = scene.robot_pose.linear().transpose() * Eigen::Vector3d(0.0, 0.0, -9.81);

  hands_.clear();
  hands_.resize(2);
  for (int side = 0; side < 2; ++side) {
    const model::EndEffector* eef = eefs_->Find(kSides[side]);
    if (eef == nullptr) continue;
    Hand& hand = hands_[static_cast<std::size_t>(side)];
    hand.eef = eef->name;
    hand.chains[0] = std::make_unique<model::Chain>(eefs_->MakeChain(*tree_, eef->name, false));
    hand.chains[1] = std::make_unique<model::Chain>(eefs_->MakeChain(*tree_, eef->name, true));
    // The sensor frame is the first hand link that can carry it (the simulator's weld above
    // hand_<side>); the wrench messages' frame_id may name another one later.
    std::string error;
    for (const std::string& link : eef->hand_links) {
      try {
        BuildControllers(hand, link);
        break;
      } catch (const InputError& e) {
        error = e.what();
      }
    }
    AMBIDEX_THROW_UNLESS(hand.controllers[0] != nullptr, InputError,
                         "component '{}': end effector '{}' has no hand link that can carry the "
                         "F/T sensor: {}",
                         name(), eef->name, error);
  }
  AMBIDEX_THROW_UNLESS(hands_[0].controllers[0] || hands_[1].controllers[0], InputError,
                       "component '{}': {} has no end effector called left or right", name(),
                       scene.end_effectors.string());
  q_ = Eigen::VectorXd::Zero(tree_->num_dofs());
  qd_ = Eigen::VectorXd::Zero(tree_->num_dofs());
  command_tree_ = qd_;
  commands_ = CommandHistory(static_cast<std::size_t>(tree_->num_dofs()));
  qd_previous_ = qd_;
  qdd_ = qd_;
  pairing_ = StatePairing(static_cast<std::size_t>(tree_->num_dofs()), kStatesKept,
                          kWrenchesWaiting, joint_state_wait_s);
  msgs::SetString(command_->header.frame_id, tree_->link(0).name);
  logger().info("compliance on {}{}{} (sensor {} / {}), deadband {} N, collision {} N",
                hands_[0].eef, hands_[0].eef.empty() || hands_[1].eef.empty() ? "" : " and ",
                hands_[1].eef, hands_[0].sensor_link, hands_[1].sensor_link, params_.force_deadband,
                params_.collision_force);
  return CallbackReturn::kSuccess;
}

CallbackReturn ReactiveComponent::on_activate() {
  has_joint_state_ = false;
  velocities_valid_ = false;
  has_previous_joints_ = false;
  qdd_valid_ = false;
  command_tree_.setZero();
  commands_.Clear();
  pairing_.Clear();
  pairing_stale_ = false;
  active_hand_ = -1;
  status_names_.clear();
  for (Hand& hand : hands_) {
    for (auto& c : hand.controllers)
      if (c) c->Reset();
  }
  return CallbackReturn::kSuccess;
}

CallbackReturn ReactiveComponent::on_cleanup() {
  hands_.clear();
  eefs_.reset();
  tree_.reset();
  return CallbackReturn::kSuccess;
}

void ReactiveComponent::BuildControllers(Hand& hand, const std::string& sensor_link) {
  std::unique_ptr<ComplianceController> built[2];
  for (int v = 0; v < 2; ++v)
    built[v] =
        std::make_unique<ComplianceController>(*tree_, *hand.chains[v], sensor_link, params_);
  for (int v = 0; v < 2; ++v) {
    hand.controllers[v] = std::move(built[v]);
    if (hand.holding)
      hand.controllers[v]->SetHeldObject(held_object_mass_, hand.controllers[v]->tcp_in_sensor());
  }
  hand.sensor_link = sensor_link;
}

ReactiveComponent::Hand* ReactiveComponent::FindHand(std::string_view eef) {
  for (Hand& hand : hands_) {
    if (!hand.eef.empty() && hand.eef == eef) return &hand;
  }
  return nullptr;
}

void ReactiveComponent::OnJointState(const ambidex_msgs_JointState& msg) {
  if (!tree_) return;
  if (!SameNames(msg.names, joint_names_)) {
    joint_names_ = msgs::ToStrings(msg.names);
    dof_of_joint_.clear();
    for (const std::string& n : joint_names_) {
      const int joint = tree_->FindJoint(n);
      dof_of_joint_.push_back(joint >= 0 ? tree_->joint(joint).dof : -1);
    }
  }
  const auto position = msgs::View(msg.position);
  const auto velocity = msgs::View(msg.velocity);
  if (position.size() != joint_names_.size()) {
    logger().warn("joint state with {} names and {} positions ignored", joint_names_.size(),
                  position.size());
    return;
  }
  velocities_valid_ = velocity.size() == joint_names_.size();
  for (std::size_t i = 0; i < joint_names_.size(); ++i) {
    const int dof = dof_of_joint_[i];
    if (dof < 0) continue;
    q_[dof] = position[i];
    qd_[dof] = velocities_valid_ ? velocity[i] : 0.0;
  }
  has_joint_state_ = true;
  const double t = Seconds(msg.header.stamp);
  qdd_valid_ = false;
  if (velocities_valid_ && has_previous_joints_ && t > joint_time_) {
    // The command that drove the servo since the previous joint state, paired by stamp; none
    // received yet (no execution: zero), or not arrived for this interval: difference instead.
    const Eigen::VectorXd* command =
        commands_.empty() ? &command_tree_ : commands_.InEffectAt(joint_time_, command_max_age_s_);
    if (command != nullptr) {
      EstimateServoAcceleration(*command, qd_previous_, qd_, t - joint_time_,
                                servo_max_acceleration_, servo_period_s_, qdd_);
      qdd_valid_ = true;
    }
  }
  qd_previous_ = qd_;
  joint_time_ = t;
  has_previous_joints_ = velocities_valid_;
  const Eigen::VectorXd& none = ComplianceController::kNoVector;
  pairing_.AddState(t, q_, velocities_valid_ ? qd_ : none,
                    servo_model_ && qdd_valid_ ? qdd_ : none);
  pairing_.Drain(std::bind_front(&ReactiveComponent::ProcessWrench, this));
}

void ReactiveComponent::OnStatus(const ambidex_msgs_ExecutionStatus& msg) {
  if (!tree_) return;
  if (!SameNames(msg.names, status_names_)) {
    status_names_ = msgs::ToStrings(msg.names);
    status_dofs_.clear();
    for (const std::string& n : status_names_) {
      const int joint = tree_->FindJoint(n);
      status_dofs_.push_back(joint >= 0 ? tree_->joint(joint).dof : -1);
    }
    active_hand_ = -1;
    for (std::size_t h = 0; h < hands_.size() && active_hand_ < 0; ++h) {
      Hand& hand = hands_[h];
      for (int v = 0; v < 2 && hand.chains[v]; ++v) {
        if (hand.chains[v]->joint_names() != status_names_) continue;
        active_hand_ = static_cast<int>(h);
        if (hand.active != v) {
          hand.active = v;
          hand.controllers[v]->Reset();
        }
        break;
      }
    }
    if (active_hand_ < 0 && !status_names_.empty() && !warned_status_) {
      logger().info(
          "execution/status names joints that are no end effector's chain (a head-only path); "
          "monitoring every hand");
      warned_status_ = true;
    }
  }
  // The velocities the execution commanded in its last loop: what the servos track now.
  const auto command = msgs::View(msg.command);
  command_tree_.setZero();
  if (command.size() == status_dofs_.size()) {
    for (std::size_t i = 0; i < command.size(); ++i) {
      if (status_dofs_[i] >= 0 && std::isfinite(command[i]))
        command_tree_[status_dofs_[i]] = command[i];
    }
  }
  commands_.Add(Seconds(msg.header.stamp), command_tree_);
  if (msg.id != status_id_) {
    status_id_ = msg.id;
    // A new request starts from a clean slate: the previous latched stop is released.
    if (active_hand_ >= 0) {
      Hand& hand = hands_[static_cast<std::size_t>(active_hand_)];
      hand.controllers[hand.active]->Reset();
    }
  }
}

void ReactiveComponent::OnHandState(const ambidex_msgs_HandState& msg) {
  Hand* hand = FindHand(msgs::View(msg.eef));
  if (hand == nullptr || !hand->controllers[0]) return;
  const bool holding = msgs::View(msg.grasped_object).size() > 0;
  if (holding == hand->holding) return;
  hand->holding = holding;
  for (auto& c : hand->controllers)
    c->SetHeldObject(holding ? held_object_mass_ : 0.0, c->tcp_in_sensor());
  logger().info("hand {} {}", hand->eef, holding ? "holds an object" : "is empty");
}

void ReactiveComponent::OnWrench(int side, const ambidex_msgs_Wrench& msg) {
  if (!tree_) return;
  Hand& hand = hands_[static_cast<std::size_t>(side)];
  if (!hand.controllers[0]) return;
  if (active_hand_ >= 0 && active_hand_ != side) return;  // the other hand is executed
  if (!has_joint_state_) {
    if (!warned_no_joints_) logger().info("waiting for robot/joint_state");
    warned_no_joints_ = true;
    return;
  }
  const std::string_view frame = msgs::View(msg.header.frame_id);
  if (!frame.empty() && frame != hand.sensor_link) {
    try {
      BuildControllers(hand, std::string(frame));
      logger().info("hand {}: the F/T sensor frame is '{}'", hand.eef, frame);
    } catch (const InputError& e) {
      logger().error("hand {}: wrench frame '{}' rejected: {}", hand.eef, frame, e.what());
      return;
    }
  }
  WrenchSample wrench;
  wrench.hand = side;
  wrench.stamp = Seconds(msg.header.stamp);
  wrench.force = Eigen::Vector3d(msg.force[0], msg.force[1], msg.force[2]);
  wrench.torque = Eigen::Vector3d(msg.torque[0], msg.torque[1], msg.torque[2]);
  pairing_.AddWrench(wrench, std::bind_front(&ReactiveComponent::ProcessWrench, this));
}

void ReactiveComponent::ProcessWrench(const WrenchSample& wrench, const JointSample& state,
                                      bool stale) {
  if (stale != pairing_stale_) {
    if (stale) {
      logger().warn(
          "joint states late by more than {} s: wrenches paired with the newest joint state, "
          "without the hand's inertial load",
          pairing_.max_wait_s());
    } else {
      logger().info("joint states caught up ({} wrenches paired stale so far)",
                    pairing_.stale_pairings());
    }
    pairing_stale_ = stale;
  }
  Hand& hand = hands_[static_cast<std::size_t>(wrench.hand)];
  ComplianceController& controller = *hand.controllers[hand.active];
  const Eigen::VectorXd& none = ComplianceController::kNoVector;
  const bool velocity = state.has_velocity && !stale;
  const bool acceleration = velocity && state.has_acceleration;
  const ComplianceOutput& out =
      controller.Update(wrench.stamp, wrench.force, wrench.torque, state.q,
                        velocity ? Eigen::Ref<const Eigen::VectorXd>(state.qd)
                                 : Eigen::Ref<const Eigen::VectorXd>(none),
                        acceleration ? Eigen::Ref<const Eigen::VectorXd>(state.qdd)
                                     : Eigen::Ref<const Eigen::VectorXd>(none));
  if (out.error != ComplianceError::kNone) {
    logger().warn("hand {}: wrench sample rejected ({})", hand.eef, ToString(out.error));
  }
  if (out.mode != hand.last_mode) {
    if (out.mode == ComplianceMode::kStop) {
      logger().warn(
          "hand {}: collision ({}): |F| {:.1f} N, |tau| {:.1f} Nm, {:.0f} N/s; stopped "
          "until the next execution request",
          hand.eef, ToString(out.stop_cause), out.raw.force.norm(), out.raw.torque.norm(),
          out.force_rate);
    } else {
      logger().info("hand {}: {} (|F| {:.1f} N)", hand.eef, ToString(out.mode),
                    out.filtered.force.norm());
    }
    hand.last_mode = out.mode;
  }
  ambidex_msgs_ComplianceCommand& cmd = *command_;
  cmd.header.stamp = StampOf(wrench.stamp);
  if (msgs::View(cmd.eef) != hand.eef) msgs::SetString(cmd.eef, hand.eef);
  switch (out.mode) {
    case ComplianceMode::kIdle:
      cmd.mode = ambidex_msgs_COMPLIANCE_IDLE;
      break;
    case ComplianceMode::kYield:
      cmd.mode = ambidex_msgs_COMPLIANCE_YIELD;
      break;
    case ComplianceMode::kStop:
      cmd.mode = ambidex_msgs_COMPLIANCE_STOP;
      break;
  }
  if (!SameNames(cmd.names, controller.chain().joint_names()))
    msgs::Assign(cmd.names, controller.chain().joint_names());
  msgs::Assign(cmd.velocity_offset,
               std::span<const double>(out.velocity_offset.data(),
                                       static_cast<std::size_t>(out.velocity_offset.size())));
  for (int k = 0; k < 3; ++k) {
    cmd.force[k] = out.filtered.force[k];
    cmd.torque[k] = out.filtered.torque[k];
  }
  compliance_out_.Publish(cmd);
}

}  // namespace ambidex::reactive
