#pragma once
/// @file
/// Parameters of the Simbody robot simulator. Plain structs with documented defaults, so a
/// component can fill them from its declared parameters and tests can tweak single fields.
/// C++17- and C++20-safe: no Simbody types (the simulator itself compiles as C++17).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "framework/robotics/geometry/shape.hpp"

namespace ambidex::simulation {

/// The contact shapes of one hand link, replacing that link's URDF collision geometry in the
/// simulation only (the planner keeps the URDF's). A hand is open until Simulator::Grasp closes it
/// and open again after Simulator::Release: the open shapes touch the scene while it is open, the
/// closed shapes while it is closed. See hand_contact.hpp for ARMAR-III's.
struct HandContactSpec {
  std::string link;                           ///< URDF link the shapes are fixed to
  std::vector<geometry::PlacedShape> open;    ///< in the link frame
  std::vector<geometry::PlacedShape> closed;  ///< in the link frame
};

/// A 6-axis force/torque sensor placed on the child side of one URDF joint.
/// The sensor frame is the joint's child link frame; the reading is the load that the child
/// subtree (the hand) applies to the parent side (the forearm): at rest it is the hand's weight.
struct FtSensorSpec {
  std::string name;   ///< e.g. "left"; names the wrench output
  std::string joint;  ///< URDF joint whose child link carries the sensor, e.g. "wrist_2_left"
};

/// Everything that shapes the simulated robot. Defaults model ARMAR-III's joint controllers.
struct SimulatorParams {
  /// Servo and integration rate [Hz]. One fixed semi-explicit Euler step per servo period, the
  /// motor torques held over it.
  double servo_rate_hz = 1000.0;
  /// Gravity in the world frame [m/s^2] (REP-103: z up).
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
  /// Pose of the URDF root link (`base_link`) in the world.
  Eigen::Isometry3d robot_pose = Eigen::Isometry3d::Identity();
  /// Without a command for this long [s] the servo targets zero velocity. <= 0 disables it.
  double watchdog_s = 0.1;
  /// Joint acceleration limit of the servo [rad/s^2] (Simox: 10). <= 0 means instantaneous.
  double max_acceleration = 10.0;
  /// Velocity limit used for joints whose URDF `velocity` limit is missing or zero [rad/s].
  double default_velocity_limit = 1.0;
  /// Torque (force) limit of joints whose URDF `effort` limit is missing or zero [Nm or N].
  double default_effort_limit = 100.0;
  /// Servo gains, per unit of joint-space inertia (the torque goes through M(q)): the commanded
  /// acceleration is a_ref + servo_damping (v_ref - v) + servo_stiffness (q_ref - q), q_ref the
  /// integrated reference velocity. Defaults: critically damped, time constant 2/300 s
  /// (velocity step settles to 1 % in about 25 ms). servo_damping / servo_rate_hz must be <= 1
  /// and servo_stiffness / servo_rate_hz^2 <= 0.25 (stable semi-explicit Euler).
  double servo_damping = 300.0;      ///< [1/s]
  double servo_stiffness = 22500.0;  ///< [1/s^2]
  /// How far the reference position may run ahead of a joint that a load holds back [rad or m]
  /// (anti-windup of the stiffness term).
  double servo_max_position_error = 0.05;

  /// Rate at which the robot's joint state is sampled [Hz]; servo_rate_hz must be a multiple.
  double joint_state_rate_hz = 100.0;
  /// Standard deviation of the per-joint encoder calibration offset [rad], drawn once from the
  /// seed (0.005 rad = 0.29 deg). The offset is in every published position, never in the truth.
  double encoder_offset_std = 0.005;
  /// Explicit calibration offsets [rad] by URDF joint name, e.g. {"elbow_right": 0.02}: each
  /// replaces the drawn offset of its joint (the other joints keep theirs, and the draw does not
  /// change, so a seed gives the same offsets elsewhere with or without this map). A name that
  /// is not a simulated joint is an InputError naming `encoder_offsets` (see Simulator).
  std::map<std::string, double> encoder_offsets;
  /// Standard deviation of the white noise on each published position [rad].
  double encoder_noise_std = 1e-4;
  /// Quantisation step of the published position [rad] (2 pi / 2^16). <= 0 disables it.
  double encoder_quantum = 9.587379924285257e-05;

  /// Rate at which the wrist wrenches are sampled [Hz]; servo_rate_hz must be a multiple.
  double wrench_rate_hz = 100.0;
  /// Standard deviation of the force noise per axis [N] and of the torque noise [Nm].
  double ft_force_noise_std = 0.05;
  double ft_torque_noise_std = 0.005;
  /// The F/T sensors. Empty: one per side S in {left, right}: on the fixed joint above link
  /// `hand_S` if there is one, else on joint `wrist_2_S` (split: a light flange turns, the hand
  /// is welded to it), if present.
  std::vector<FtSensorSpec> ft_sensors;

  /// Stiffness of the penalty contact between robot collision shapes and scene bodies [N/m].
  double contact_stiffness = 2e4;
  /// Free objects slide on their support when the robot pushes them harder than
  /// object_friction x mass x g (SceneContact, ObjectPush); false: every scene body is fixed.
  /// Off by default. Use it with an open-hand contact model (hand_contact, e.g.
  /// Armar3HandContact()): with the URDF hand of ARMAR-III (one rigid link whose straight finger
  /// box reaches 6 cm past the TCP) the hand overlaps the target by ~4 cm at every planned grasp
  /// of scenes/kitchen.yaml and would shove it; the open hand clears it by >= 5 cm
  /// (hand_contact_test).
  bool push_objects = false;
  /// Coulomb friction between a free object and its support (with push_objects).
  double object_friction = 0.5;
  /// Hand links whose contact with the scene uses open/closed shapes instead of their URDF
  /// collision geometry. Empty: every link uses its URDF geometry, open or closed. A link the
  /// URDF does not have is an InputError naming `hand_contact` (see Simulator).
  std::vector<HandContactSpec> hand_contact;

  /// Latency added to every velocity command before the servo sees it [s].
  double command_lag_s = 0.0;
  /// Probability that a velocity command is lost [0, 1).
  double command_drop_probability = 0.0;

  /// Bodies lighter than this (massless URDF links) get this mass [kg] ...
  double min_body_mass = 0.01;
  /// ... and every body's central inertia gets at least this principal moment [kg m^2].
  double min_body_inertia = 1e-6;

  /// Simulated seconds per wall-clock second in Step(): 0 runs as fast as possible, 1 is real time.
  double realtime_factor = 0.0;
  /// Seed of every random draw (encoder offsets, noise, dropped commands).
  std::uint64_t seed = 1;

  /// Throws ambidex::InputError naming the first bad field.
  void Validate() const;
};

/// Parses the `encoder_offsets` of a graph ("JOINT=OFFSET" entries, radians, e.g.
/// "elbow_right=0.02"; graph parameters are scalars or lists, not maps) into
/// SimulatorParams::encoder_offsets.
/// @throws InputError naming `field`, the entry's index and text: not JOINT=OFFSET, an offset that
/// is not a finite number, or a joint given twice.
std::map<std::string, double> ParseEncoderOffsets(const std::vector<std::string>& entries,
                                                  const std::string& field = "encoder_offsets");

}  // namespace ambidex::simulation
