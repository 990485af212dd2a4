#pragma once
/// @file
/// The robot simulator: a Simbody multibody built from a URDF, driven by joint velocity commands
/// and read through sensors that see the world the way the robot does (encoder offsets, noise,
/// quantisation, a noisy wrist F/T sensor). The truth is available separately for tests and
/// simulated cameras, never on the robot's own topics.
///
/// Why a pimpl: Simbody 3.7 headers do not compile as C++20, so this header carries no SimTK
/// type and can be included by C++20 code; the implementation compiles as C++17.
///
/// Servo model: each joint is a stiff torque-limited velocity servo stepped at 1 kHz. The
/// reference is the command after the watchdog, the velocity limit, the acceleration limit and a
/// braking clamp that keeps it inside the position limits; its integral is the reference position.
/// The servo asks every joint for a_ref + Kd (v_ref - v) + Kp (q_ref - q) (gains per unit of
/// joint-space inertia, critically damped by default) and computes the motor torques that give
/// those accelerations with the robot's inverse dynamics (gravity, Coriolis, pushes, payloads,
/// contact; tree_dynamics_internal.hpp). Torques are clamped to the per-joint effort limits; when
/// one would exceed it, the whole acceleration request is scaled down first (the joints slow down
/// together instead of fighting through the coupling), and a load that the limits cannot hold
/// drags the joint (the true accelerations then come from M^-1). Torques are held over the tick;
/// a fixed semi-explicit Euler step integrates (u += dt udot, q += dt u), then the velocity
/// limit and the position limits (inelastic end stops) are enforced on the true state, at every
/// tick. The sensors are realized by Simbody from the same model and the same torques (the wrist
/// reactions; ReferenceAccelerations() checks the two dynamics agree). Why not Simbody's
/// integrators: they were several times slower and allocate on every call; see
/// docs/decisions/015-own-servo-dynamics.md.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "components/simulation/scene_body.hpp"
#include "components/simulation/simulator_params.hpp"

namespace ambidex::simulation {

/// One sample of the joints, in the order of Simulator::joint_names().
struct JointState {
  double time = 0.0;         ///< simulation time of the sample [s]
  std::uint64_t seq = 0;     ///< increments with every new sample; 0 = none yet
  Eigen::VectorXd position;  ///< [rad] (robot view: with offset, noise, quantisation)
  Eigen::VectorXd velocity;  ///< [rad/s]
  Eigen::VectorXd effort;    ///< motor torque of the servo [Nm]
};

/// One sample of a 6-axis F/T sensor, expressed in the sensor frame.
struct Wrench {
  double time = 0.0;
  std::uint64_t seq = 0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< [N]
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  ///< [Nm] about the sensor origin
};

/// A force on a link for a time window (a scripted push, a "human correction").
struct ExternalForce {
  std::string link;                                       ///< URDF link name
  Eigen::Vector3d force_world = Eigen::Vector3d::Zero();  ///< [N], world frame
  Eigen::Vector3d point_link = Eigen::Vector3d::Zero();   ///< application point, link frame [m]
  double start_s = 0.0;                                   ///< simulation time it starts [s]
  double duration_s = 0.0;                                ///< how long it acts [s]
};

/// Simulates one URDF robot. Not copyable; movable. Not thread-safe: one caller steps it.
class Simulator final {
 public:
  /// Builds the multibody from the URDF: revolute/continuous joints become pins about the URDF
  /// axis, prismatic joints sliders, fixed joints are merged into their parent body (except the
  /// F/T sensor joints, which become welds). Masses and inertias come from the URDF.
  /// @param urdf_path a URDF file; the root link is placed at params.robot_pose
  /// @throws ambidex::InputError naming the file (unreadable, unparsable, floating/planar joint,
  ///   revolute joint with lower > upper) or the parameter field (bad params, unknown sensor joint)
  Simulator(const std::string& urdf_path, SimulatorParams params = {});
  ~Simulator();
  Simulator(Simulator&&) noexcept;
  Simulator& operator=(Simulator&&) noexcept;
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// The actuated joints (revolute, continuous, prismatic) in URDF depth-first order.
  const std::vector<std::string>& joint_names() const;
  /// Index of a joint in joint_names(). @throws ambidex::InputError for an unknown name.
  std::size_t JointIndex(const std::string& name) const;
  std::size_t num_joints() const;
  /// Joint limits (lower = -inf, upper = +inf for continuous joints) and velocity limits.
  const Eigen::VectorXd& lower_limits() const;
  const Eigen::VectorXd& upper_limits() const;
  const Eigen::VectorXd& velocity_limits() const;
  const SimulatorParams& params() const;

  /// Sets the true joint positions (clamped into the limits) and zero velocity; resets nothing
  /// else. For start configurations. @throws ambidex::InputError on a size mismatch.
  void SetJointPositions(const Eigen::VectorXd& q);

  /// Sends one joint velocity command [rad/s] (order of joint_names()), as a message arriving now:
  /// it may be dropped, and it reaches the servo after params().command_lag_s.
  /// Real-time safe (no allocation). @throws ambidex::InputError on a size mismatch.
  void CommandJointVelocities(const Eigen::VectorXd& velocity);

  /// Advances the simulation by dt, rounded to whole servo periods (at least one), paced by
  /// params().realtime_factor. Real-time safe apart from the optional sleep.
  /// @throws ambidex::InputError if dt is negative or not finite.
  void Step(double dt);

  /// Simulation time [s]; starts at 0.
  double time() const;
  /// Number of servo periods simulated so far.
  std::uint64_t step_count() const;

  /// Latest joint state sample as the robot's encoders see it (seq 0 before the first sample).
  const JointState& joint_state() const;
  /// The true joint state now (no offset, noise or quantisation). Never publish it as the robot's.
  const JointState& true_joint_state() const;
  /// The true joint accelerations of the last servo tick (from the servo's own dynamics) and
  /// Simbody's forward dynamics of the current state under the current motor torques (the
  /// reference model). They agree (to rounding) at every sample; a test checks it.
  const Eigen::VectorXd& true_accelerations() const;
  Eigen::VectorXd ReferenceAccelerations() const;
  /// Per-joint torque limits [Nm, or N for prismatic joints]: URDF effort, else
  /// params().default_effort_limit.
  const Eigen::VectorXd& effort_limits() const;
  /// The per-joint encoder calibration offsets [rad] drawn from the seed.
  const Eigen::VectorXd& encoder_offsets() const;
  /// True while the watchdog holds the servo at zero because commands stopped arriving.
  bool watchdog_active() const;
  /// When the servos last received a command [s of simulation time]; -infinity before the first.
  double last_command_time() const;
  /// Commands sent / delivered to the servo (not dropped) so far.
  std::uint64_t commands_sent() const;
  std::uint64_t commands_delivered() const;

  /// The F/T sensors, in the order of their specs.
  const std::vector<std::string>& ft_sensor_names() const;
  /// Index of a sensor in ft_sensor_names(). @throws ambidex::InputError for an unknown name.
  std::size_t FtSensorIndex(const std::string& name) const;
  /// Latest noisy wrench sample of a sensor. @pre index < ft_sensor_names().size()
  const Wrench& wrench(std::size_t index) const;
  /// The noise-free wrench of a sensor now (the truth, for tests).
  Wrench TrueWrench(std::size_t index) const;
  /// Name of the link whose frame is the sensor frame.
  const std::string& ft_sensor_link(std::size_t index) const;

  /// True pose of a link in the world now. @throws ambidex::InputError for an unknown link.
  Eigen::Isometry3d TrueLinkPose(const std::string& link) const;
  /// Total mass [kg] of the link and of everything attached below it (truth, from the URDF).
  double SubtreeMass(const std::string& link) const;

  /// Schedules a force on a link. @throws ambidex::InputError for an unknown link or bad window.
  void ApplyExternalForce(const ExternalForce& force);

  /// Adds an obstacle or a graspable object to the world (contact with the robot's collision
  /// geometry shows up in the wrenches). @throws ambidex::InputError on a duplicate name or a bad
  /// size.
  void AddSceneBody(const SceneBody& body);
  /// The scene bodies, in the order added.
  std::size_t num_scene_bodies() const;
  /// Scene body i as added (shape, mass; its pose field is not updated while grasped).
  const SceneBody& scene_body(std::size_t i) const;
  /// True pose of scene body i now. Real-time safe.
  Eigen::Isometry3d SceneBodyPose(std::size_t i) const;
  /// True pose of a scene body now (objects move with the hand while grasped).
  Eigen::Isometry3d SceneBodyPose(const std::string& name) const;
  /// Closes the hand on the link's body: attaches the nearest graspable object whose surface lies
  /// within `max_distance` of the link origin to that link (its weight then loads the wrist
  /// sensor), and the body's closed contact shapes replace its open ones
  /// (SimulatorParams::hand_contact), also when nothing was in reach.
  /// @return the object's name, or "" if none was close enough.
  std::string Grasp(const std::string& link, double max_distance);
  /// Opens the hand: releases whatever object the link holds (it stays where it is) and the open
  /// contact shapes come back. @return the object's name or "".
  std::string Release(const std::string& link);
  /// Whether the hand on the link's body is closed (Grasp() since the last Release()).
  /// @throws ambidex::InputError for an unknown link.
  bool HandClosed(const std::string& link) const;
  /// Total normal contact force [N] between the robot and the scene at the last sensor sample.
  double contact_force() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ambidex::simulation
