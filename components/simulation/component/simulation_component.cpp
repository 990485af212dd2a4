#include "components/simulation/component/simulation_component.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <string_view>

#include "components/simulation/hand_contact.hpp"
#include "components/simulation/scene_setup.hpp"
#include "framework/common/check.hpp"
#include "framework/common/error.hpp"
#include "framework/msgs/pose_conversion.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "framework/robotics/scene/scene_loader.hpp"

namespace ambidex::simulation {

using component::CallbackReturn;
using component::ParamSpec;
using component::ParamType;
using component::Qos;
using component::ReadOnlyNumber;

SimulationComponent::SimulationComponent(const component::ComponentOptions& options)
    : Component(options) {
  const SimulatorParams d;
  DeclareParam<std::string>("urdf", "robots/armar3/armar3.urdf",
                            "robot URDF (ignored when scene is set)", true);
  DeclareParam<std::string>("scene", "", "scene file: robot, pose, start, obstacles, objects",
                            true);
  DeclareParam(
      ReadOnlyNumber("realtime_factor", 1.0, "simulated seconds per wall-clock second", 0.0, true));
  DeclareParam(ReadOnlyNumber("step_s", 0.01, "simulated time per executor tick [s]", 0.0, true));
  DeclareParam(ReadOnlyNumber("servo_rate_hz", d.servo_rate_hz, "servo and integration rate [Hz]",
                              0.0, true));
  DeclareParam(ReadOnlyNumber("joint_state_rate_hz", d.joint_state_rate_hz, "joint state rate [Hz]",
                              0.0, true));
  DeclareParam(
      ReadOnlyNumber("wrench_rate_hz", d.wrench_rate_hz, "wrist wrench rate [Hz]", 0.0, true));
  DeclareParam(ReadOnlyNumber("watchdog_s", d.watchdog_s,
                              "stop when no command for this long [s]; 0: off", 0.0, false));
  DeclareParam(ReadOnlyNumber("command_max_age_s", CommandGateParams{}.max_age_s,
                              "refuse a stamped velocity command older than this, or stamped this "
                              "far ahead of the simulation clock [s]",
                              0.0, true));
  DeclareParam(ReadOnlyNumber("max_acceleration", d.max_acceleration,
                              "servo acceleration limit [rad/s^2]; 0: none", 0.0, false));
  DeclareParam(ReadOnlyNumber("servo_damping", d.servo_damping,
                              "servo velocity gain per unit joint inertia [1/s]", 0.0, true));
  DeclareParam(ReadOnlyNumber("servo_stiffness", d.servo_stiffness,
                              "servo position gain per unit joint inertia [1/s^2]", 0.0, false));
  DeclareParam(ReadOnlyNumber("default_effort_limit", d.default_effort_limit,
                              "torque limit of joints without a URDF effort [Nm]", 0.0, true));
  DeclareParam(ReadOnlyNumber("encoder_offset_std", d.encoder_offset_std,
                              "per-joint calibration offset std [rad]", 0.0, false));
  DeclareParam<std::vector<std::string>>(
      "encoder_offsets", {},
      "explicit calibration offsets JOINT=OFFSET [rad] that replace the drawn ones, e.g. "
      "[elbow_right=0.02]",
      true);
  DeclareParam(ReadOnlyNumber("encoder_noise_std", d.encoder_noise_std, "encoder noise std [rad]",
                              0.0, false));
  DeclareParam(ReadOnlyNumber("encoder_quantum", d.encoder_quantum,
                              "encoder quantisation step [rad]; 0: none", 0.0, false));
  DeclareParam(ReadOnlyNumber("ft_force_noise_std", d.ft_force_noise_std, "F/T force noise std [N]",
                              0.0, false));
  DeclareParam(ReadOnlyNumber("ft_torque_noise_std", d.ft_torque_noise_std,
                              "F/T torque noise std [Nm]", 0.0, false));
  DeclareParam(ReadOnlyNumber("contact_stiffness", d.contact_stiffness,
                              "hand-scene contact stiffness [N/m]", 0.0, true));
  DeclareParam<bool>("push_objects", d.push_objects,
                     "free objects slide when the robot pushes them harder than their friction",
                     true);
  DeclareParam(ReadOnlyNumber("object_friction", d.object_friction,
                              "Coulomb friction of a free object on its support", 0.0, false));
  DeclareParam<std::string>("hand_contact", "urdf",
                            "hand contact shapes: urdf (the URDF collision geometry) or armar3 "
                            "(ARMAR-III's open hand until a close, hand_contact.hpp)",
                            true);
  DeclareParam(ReadOnlyNumber("command_lag_s", d.command_lag_s,
                              "latency added to every command [s]", 0.0, false));
  DeclareParam(ReadOnlyNumber("command_drop_probability", d.command_drop_probability,
                              "probability a command is lost", 0.0, false));
  DeclareParam<std::int64_t>("seed", 1, "seed of every random draw", true);
  DeclareParam<std::string>("end_effectors", "",
                            "end-effector file whose hands close (\"\": the scene file's)", true);
  const HandParams hand;
  DeclareParam(ReadOnlyNumber("grasp_max_distance", hand.max_distance,
                              "farthest object surface from the TCP that a closing hand grasps [m]",
                              0.0, false));
  DeclareParam(ReadOnlyNumber("hand_close_s", hand.close_s,
                              "simulated time from HAND_CLOSE until the hand is closed [s]", 0.0,
                              false));
  DeclareParam(ReadOnlyNumber("hand_state_rate_hz", 2.0,
                              "rate of the periodic hand state (besides on change) [Hz]", 0.0,
                              true));

  joint_state_out_ = DeclareOutputPort<ambidex_msgs_JointState>("joint_state", "robot/joint_state",
                                                                Qos::Reliable(10));
  wrench_left_out_ =
      DeclareOutputPort<ambidex_msgs_Wrench>("wrench_left", "robot/wrench_left", Qos::Reliable(10));
  wrench_right_out_ = DeclareOutputPort<ambidex_msgs_Wrench>("wrench_right", "robot/wrench_right",
                                                             Qos::Reliable(10));
  clock_out_ = DeclareOutputPort<ambidex_msgs_Clock>("clock", "clock", Qos::BestEffort(1));
  truth_out_ = DeclareOutputPort<ambidex_msgs_JointState>(
      "true_joint_state", "sim/true_joint_state", Qos::Reliable(10));
  objects_out_ = DeclareOutputPort<ambidex_msgs_ObjectList>("true_objects", "sim/true_objects",
                                                            Qos::Reliable(10));
  hand_state_out_ = DeclareOutputPort<ambidex_msgs_HandState>(
      "hand_state", "robot/hand_state",
      Qos{component::Reliability::kReliable, component::Durability::kTransientLocal, 8});
  DeclareInputPort<ambidex_msgs_HandCommand>(
      "hand_command", "robot/hand_command", Qos::Reliable(10),
      [this](const ambidex_msgs_HandCommand& msg) { OnHandCommand(msg); });
  DeclareInputPort<ambidex_msgs_JointVelocityCommand>(
      "joint_velocity_command", "robot/joint_velocity_command", Qos::Reliable(10),
      [this](const ambidex_msgs_JointVelocityCommand& msg) { OnCommand(msg); });

  step_s_ = GetParam<double>("step_s");
  const double rtf = GetParam<double>("realtime_factor");
  DeclarePeriodic(
      std::chrono::nanoseconds(std::max<std::int64_t>(1, std::llround(step_s_ / rtf * 1e9))),
      [this] { Tick(); });
}

SimulationComponent::~SimulationComponent() = default;

CallbackReturn SimulationComponent::on_configure() {
  if (uses_sim_time()) {
    // Its periodic step would wait for the clock that only this component publishes.
    logger().error("the simulation publishes the clock; it cannot run with use_sim_time = true");
    return CallbackReturn::kFailure;
  }
  SimulatorParams p;
  p.servo_rate_hz = GetParam<double>("servo_rate_hz");
  p.joint_state_rate_hz = GetParam<double>("joint_state_rate_hz");
  p.wrench_rate_hz = GetParam<double>("wrench_rate_hz");
  p.watchdog_s = GetParam<double>("watchdog_s");
  p.max_acceleration = GetParam<double>("max_acceleration");
  p.servo_damping = GetParam<double>("servo_damping");
  p.servo_stiffness = GetParam<double>("servo_stiffness");
  p.default_effort_limit = GetParam<double>("default_effort_limit");
  p.encoder_offset_std = GetParam<double>("encoder_offset_std");
  p.encoder_offsets =
      ParseEncoderOffsets(GetParam<std::vector<std::string>>("encoder_offsets"), "encoder_offsets");
  p.encoder_noise_std = GetParam<double>("encoder_noise_std");
  p.encoder_quantum = GetParam<double>("encoder_quantum");
  p.ft_force_noise_std = GetParam<double>("ft_force_noise_std");
  p.ft_torque_noise_std = GetParam<double>("ft_torque_noise_std");
  p.contact_stiffness = GetParam<double>("contact_stiffness");
  p.push_objects = GetParam<bool>("push_objects");
  p.object_friction = GetParam<double>("object_friction");
  const std::string hand_contact = GetParam<std::string>("hand_contact");
  AMBIDEX_THROW_UNLESS(hand_contact == "urdf" || hand_contact == "armar3", InputError,
                       "parameter hand_contact: '{}' is neither urdf nor armar3", hand_contact);
  if (hand_contact == "armar3") p.hand_contact = Armar3HandContact();
  p.command_lag_s = GetParam<double>("command_lag_s");
  p.command_drop_probability = GetParam<double>("command_drop_probability");
  p.seed = static_cast<std::uint64_t>(GetParam<std::int64_t>("seed"));
  // Pacing comes from the executor's periodic callback, not from the simulator's own sleep.
  p.realtime_factor = 0.0;
  const std::string scene_file = GetParam<std::string>("scene");
  std::string urdf = GetParam<std::string>("urdf");
  std::string eef_file = GetParam<std::string>("end_effectors");
  if (!scene_file.empty()) {
    const scene::Scene scene = scene::LoadScene(scene_file);
    urdf = scene.robot.string();
    if (eef_file.empty()) eef_file = scene.end_effectors.string();
    simulator_ = MakeSimulator(scene, p);
  } else {
    simulator_ = std::make_unique<Simulator>(urdf, p);
  }
  ConfigureHands(urdf, eef_file);
  command_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(simulator_->num_joints()));
  gate_ = std::make_unique<CommandGate>(
      simulator_->velocity_limits(),
      CommandGateParams{.max_age_s = GetParam<double>("command_max_age_s")});
  last_joint_seq_ = 0;
  last_wrench_seq_.assign(simulator_->ft_sensor_names().size(), 0);
  for (auto* sample : {&joint_state_msg_, &truth_msg_}) {
    msgs::Assign((*sample)->names, simulator_->joint_names());
    msgs::SetString((*sample)->header.frame_id, "");
  }
  // Names and shapes once; Tick() only updates stamps and poses.
  const auto objects = msgs::Resize(objects_msg_->objects,
                                    static_cast<std::uint32_t>(simulator_->num_scene_bodies()));
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const SceneBody& body = simulator_->scene_body(i);
    msgs::SetString(objects[i].name, body.name);
    const Eigen::Vector3d& d = body.shape.size;
    switch (body.shape.type) {
      case geometry::ShapeType::kBox:
        objects[i].shape.kind = ambidex_msgs_SHAPE_BOX;
        msgs::Assign(objects[i].shape.dimensions, std::vector<double>{d.x(), d.y(), d.z()});
        break;
      case geometry::ShapeType::kSphere:
        objects[i].shape.kind = ambidex_msgs_SHAPE_SPHERE;
        msgs::Assign(objects[i].shape.dimensions, std::vector<double>{d.x()});
        break;
      case geometry::ShapeType::kCylinder:
        objects[i].shape.kind = ambidex_msgs_SHAPE_CYLINDER;
        msgs::Assign(objects[i].shape.dimensions, std::vector<double>{d.x(), d.y()});
        break;
      case geometry::ShapeType::kCapsule:
        objects[i].shape.kind = ambidex_msgs_SHAPE_CAPSULE;
        msgs::Assign(objects[i].shape.dimensions, std::vector<double>{d.x(), d.y()});
        break;
    }
  }
  msgs::SetString(objects_msg_->header.frame_id, "world");
  logger().info("simulating {} joints, {} F/T sensors, step {} s", simulator_->num_joints(),
                simulator_->ft_sensor_names().size(), step_s_);
  return CallbackReturn::kSuccess;
}

void SimulationComponent::ConfigureHands(const std::string& urdf, const std::string& eef_file) {
  hands_.reset();
  std::vector<HandSpec> specs;
  if (!eef_file.empty()) {
    const model::KinematicTree tree = model::KinematicTree::FromUrdfFile(urdf);
    const model::EndEffectorSet eefs = model::EndEffectorSet::Load(eef_file, tree);
    for (const model::EndEffector& e : eefs.end_effectors())
      specs.push_back(HandSpec{e.name, e.tcp_link});
  } else {
    logger().info("no end-effector file: hand commands will be rejected");
  }
  HandParams hp;
  hp.max_distance = GetParam<double>("grasp_max_distance");
  hp.close_s = GetParam<double>("hand_close_s");
  hands_ = std::make_unique<HandController>(std::move(specs), hp, *simulator_);
  hand_state_period_s_ = 1.0 / GetParam<double>("hand_state_rate_hz");
  next_hand_state_s_ = simulator_->time();
}

CallbackReturn SimulationComponent::on_cleanup() {
  gate_.reset();
  simulator_.reset();
  hands_.reset();
  return CallbackReturn::kSuccess;
}

void SimulationComponent::OnCommand(const ambidex_msgs_JointVelocityCommand& msg) {
  if (!simulator_) return;
  const auto velocity = msgs::View(msg.velocity);
  const auto& names = simulator_->joint_names();
  command_.setZero();
  if (msg.names._length == 0 && velocity.size() == names.size()) {  // positional
    for (std::size_t j = 0; j < names.size(); ++j)
      command_[static_cast<Eigen::Index>(j)] = velocity[j];
  } else {
    const std::uint32_t n =
        std::min<std::uint32_t>(msg.names._length, static_cast<std::uint32_t>(velocity.size()));
    for (std::uint32_t i = 0; i < n; ++i) {
      const std::string_view name = msgs::View(msg.names._buffer[i]);
      bool known = false;
      for (std::size_t j = 0; j < names.size() && !known; ++j) {
        if (names[j] == name) {
          command_[static_cast<Eigen::Index>(j)] = velocity[i];
          known = true;
        }
      }
      if (!known) logger().warn("velocity command names unknown joint '{}'; ignored", name);
    }
  }
  const double stamp_s = 1e-9 * static_cast<double>(msgs::FromTime(msg.header.stamp).count());
  const CommandFault fault = gate_->Check(command_, stamp_s, simulator_->time());
  if (fault != CommandFault::kNone) {
    if (gate_->first_of_its_kind())
      logger().warn(
          "refused a velocity command: {} (stamp {:.3f} s at {:.3f} s); the arm stops. Later "
          "commands refused for this reason are counted, not logged",
          ToString(fault), stamp_s, simulator_->time());
    command_.setZero();
  }
  simulator_->CommandJointVelocities(command_);
}

void SimulationComponent::OnHandCommand(const ambidex_msgs_HandCommand& msg) {
  if (!simulator_ || !hands_) return;
  const std::string_view eef = msgs::View(msg.eef);
  if (msg.action != ambidex_msgs_HAND_OPEN && msg.action != ambidex_msgs_HAND_CLOSE) {
    logger().warn("hand command {} for '{}': unknown action {}; rejected", msg.id, eef,
                  static_cast<int>(msg.action));
    return;
  }
  const HandAction action =
      msg.action == ambidex_msgs_HAND_CLOSE ? HandAction::kClose : HandAction::kOpen;
  if (hands_->Command(eef, action, msg.id, simulator_->time(), *simulator_) ==
      HandCommandStatus::kUnknownEef) {
    std::string known;
    for (const HandStatus& h : hands_->hands())
      known += (known.empty() ? "" : ", ") + h.eef;
    logger().warn("hand command {}: no end effector '{}' (known: {}); rejected", msg.id, eef,
                  known.empty() ? "none" : known);
    return;
  }
  const HandStatus* hand = hands_->Find(eef);
  logger().info("hand '{}': {} (command {}){}", eef,
                action == HandAction::kClose ? "closing" : "open", msg.id,
                hand->closed && !hand->grasped_object.empty()
                    ? ", holding '" + hand->grasped_object + "'"
                    : std::string());
  PublishHand(*hand);
}

void SimulationComponent::PublishHand(const HandStatus& hand) {
  hand_msg_->header.stamp =
      msgs::ToTime(std::chrono::nanoseconds(std::llround(simulator_->time() * 1e9)));
  msgs::SetString(hand_msg_->header.frame_id, hand.link);
  msgs::SetString(hand_msg_->eef, hand.eef);
  hand_msg_->closed = hand.closed;
  msgs::SetString(hand_msg_->grasped_object, hand.grasped_object);
  hand_msg_->last_command_id = hand.last_command_id;
  hand_state_out_.Publish(*hand_msg_);
}

void SimulationComponent::PublishJointState(
    const JointState& state, msgs::Sample<ambidex_msgs_JointState>& sample,
    const component::OutputPort<ambidex_msgs_JointState>& port) {
  sample->header.stamp = msgs::ToTime(std::chrono::nanoseconds(std::llround(state.time * 1e9)));
  msgs::Assign(sample->position,
               std::span<const double>(state.position.data(),
                                       static_cast<std::size_t>(state.position.size())));
  msgs::Assign(sample->velocity,
               std::span<const double>(state.velocity.data(),
                                       static_cast<std::size_t>(state.velocity.size())));
  msgs::Assign(
      sample->effort,
      std::span<const double>(state.effort.data(), static_cast<std::size_t>(state.effort.size())));
  port.Publish(*sample);
}

void SimulationComponent::PublishObjects() {
  objects_msg_->header.stamp =
      msgs::ToTime(std::chrono::nanoseconds(std::llround(simulator_->time() * 1e9)));
  for (std::uint32_t i = 0; i < objects_msg_->objects._length; ++i) {
    msgs::FromIsometry(simulator_->SceneBodyPose(i), objects_msg_->objects._buffer[i].pose);
  }
  objects_out_.Publish(*objects_msg_);
}

void SimulationComponent::WatchWatchdog() {
  // The monitor reads the speed only while the watchdog holds the servos.
  const bool active = simulator_->watchdog_active();
  const Eigen::VectorXd& v = simulator_->true_joint_state().velocity;
  const double speed = active && v.size() > 0 ? v.cwiseAbs().maxCoeff() : 0.0;
  const double now = simulator_->time();
  switch (watchdog_stop_.Update(now, active, speed, simulator_->last_command_time())) {
    case WatchdogEvent::kEngagedInMotion:
      logger().warn(
          "watchdog: no velocity command for {} s at t = {:.3f} s while a joint moved at {:.3f} "
          "rad/s; the servos brake to rest",
          simulator_->params().watchdog_s, now, speed);
      break;
    case WatchdogEvent::kStill:
      logger().info("watchdog stop: the joints stand still {:.3f} s after the last command",
                    watchdog_stop_.stop_time());
      break;
    case WatchdogEvent::kNone:
      break;
  }
}

void SimulationComponent::Tick() {
  if (!simulator_) return;
  simulator_->Step(step_s_);
  ambidex_msgs_Clock clock{};
  clock.sim_time = msgs::ToTime(std::chrono::nanoseconds(std::llround(simulator_->time() * 1e9)));
  clock_out_.Publish(clock);
  WatchWatchdog();

  // Hands: the closes that completed in this step, and every hand at the low periodic rate.
  const double now = simulator_->time();
  bool publish_hands = hands_->Update(now, *simulator_);
  if (now + 5e-7 >= next_hand_state_s_) {
    next_hand_state_s_ = now + hand_state_period_s_;
    publish_hands = true;
  }
  if (publish_hands) {
    for (const HandStatus& h : hands_->hands())
      PublishHand(h);
  }

  const JointState& seen = simulator_->joint_state();
  if (seen.seq != last_joint_seq_) {
    last_joint_seq_ = seen.seq;
    PublishJointState(seen, joint_state_msg_, joint_state_out_);
    PublishJointState(simulator_->true_joint_state(), truth_msg_, truth_out_);
    if (simulator_->num_scene_bodies() > 0) PublishObjects();
  }
  for (std::size_t i = 0; i < last_wrench_seq_.size(); ++i) {
    const Wrench& w = simulator_->wrench(i);
    if (w.seq == last_wrench_seq_[i]) continue;
    last_wrench_seq_[i] = w.seq;
    const std::string& name = simulator_->ft_sensor_names()[i];
    const int side = name == "left" ? 0 : name == "right" ? 1 : -1;
    if (side < 0) continue;
    msgs::Sample<ambidex_msgs_Wrench>& msg = wrench_msg_[side];
    msg->header.stamp = msgs::ToTime(std::chrono::nanoseconds(std::llround(w.time * 1e9)));
    if (msgs::View(msg->header.frame_id) != simulator_->ft_sensor_link(i)) {
      msgs::SetString(msg->header.frame_id, simulator_->ft_sensor_link(i));
    }
    for (int k = 0; k < 3; ++k) {
      msg->force[k] = w.force[k];
      msg->torque[k] = w.torque[k];
    }
    (side == 0 ? wrench_left_out_ : wrench_right_out_).Publish(*msg);
  }
}

}  // namespace ambidex::simulation
