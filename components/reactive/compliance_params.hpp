#pragma once
/// @file
/// Parameters of the reactive compliance controller (paper section V-F). A plain struct with
/// documented defaults, so the DDS component can fill it from its declared parameters and tests
/// can tweak single fields. Defaults suit ARMAR-III's 6.6 kg hands and a 100 Hz wrist F/T sensor.
#include <Eigen/Core>

namespace ambidex::reactive {

/// Where the external wrench is expressed before it is mapped to the joints.
enum class WrenchReference {
  kSensor,  ///< at the sensor origin (the wrist): a push on the wrist translates the wrist
  kTcp      ///< at the chain's tip (the TCP): a push on the TCP translates the TCP
};

/// How the compliant twist is mapped to joint velocities.
enum class JointMapping {
  kDampedPseudoinverse,  ///< dq = J^T (J J^T + lambda^2 I)^-1 [v; w]: the point moves with v, w
  kTranspose             ///< dq = transpose_gain * J^T [v; w]: cheaper, direction only roughly
};

const char* ToString(WrenchReference reference);
const char* ToString(JointMapping mapping);

struct ComplianceParams {
  /// Gravity in the robot's base frame [m/s^2] (the world's gravity rotated by the base pose).
  Eigen::Vector3d gravity_base{0.0, 0.0, -9.81};
  /// Subtract the hand's inertial load m * a_com, with a_com differentiated from the believed
  /// joint velocities (the arm's own accelerations otherwise read as pushes of several N).
  bool compensate_inertia = true;

  /// External force / torque magnitudes below these are ignored [N], [Nm] (sensor noise, model
  /// errors of the hand's mass and centre of mass, unmodelled dynamics).
  double force_deadband = 4.0;
  double torque_deadband = 1.0;
  /// Cutoff of the first-order low-pass filter on the external wrench [Hz]; <= 0 disables it.
  double filter_cutoff_hz = 10.0;
  /// The filtered wrench must stay above a deadband this long before the controller yields [s]
  /// (a push is sustained; a short transient is not).
  double sustain_s = 0.03;

  /// Compliant twist per unit of wrench above the deadband: [m/s per N], [rad/s per Nm].
  double force_gain = 0.006;
  double torque_gain = 0.1;
  /// Caps of the compliant twist: linear [m/s] and angular [rad/s] speed.
  double max_linear_speed = 0.15;
  double max_angular_speed = 0.5;
  WrenchReference reference = WrenchReference::kSensor;
  /// Keep the hand's orientation while yielding to a pure force (torque within its deadband):
  /// true maps the full twist (angular part zero), so the TCP translates with the wrist; false
  /// maps only the linear velocity (the minimum-norm joint motion that moves the reference
  /// point), and the hand may turn on the way.
  bool hold_orientation = true;
  JointMapping mapping = JointMapping::kDampedPseudoinverse;
  /// Damping lambda of the pseudoinverse (keeps the offset bounded near singularities; the
  /// per-joint limits bound it anyway). Directions whose singular value is near lambda [m] come
  /// out shortened: ARMAR-III's bent arm has ~0.05 for a vertical push without turning the hand.
  double damping = 0.01;
  /// Gain of the transpose mapping (dq = transpose_gain * J^T * twist) [1/m^2].
  double transpose_gain = 2.0;
  /// Per-joint limit of the velocity offset [rad/s], one per chain joint. Empty: the smaller of
  /// default_max_joint_velocity and each joint's own velocity limit. The offset is scaled
  /// uniformly into these limits, so its direction is kept.
  Eigen::VectorXd max_joint_velocity;
  double default_max_joint_velocity = 0.5;

  /// A collision: the raw (unfiltered) external force or torque above these magnitudes, or the
  /// force changing faster than collision_force_rate, stops the arm (latched until Reset).
  double collision_force = 60.0;         ///< [N]
  double collision_torque = 15.0;        ///< [Nm]
  double collision_force_rate = 3000.0;  ///< [N/s]; <= 0 disables the rate test

  /// Throws ambidex::InputError naming the first bad field.
  /// @param num_joints the controller's chain size (for max_joint_velocity)
  void Validate(int num_joints) const;
};

}  // namespace ambidex::reactive
