#pragma once
/// @file
/// The reactive layer of paper section V-F: turns the wrist F/T reading into a compliant joint
/// velocity offset that moves the arm WITH an external force (a person pushing the hand away
/// is obeyed, not fought), and stops the arm on a collision.
///
/// Every wrench sample goes through: static (and inertial) load removal (HandLoad with the
/// believed FK) -> the external wrench in the base frame at the reference point (sensor origin
/// or TCP) -> collision test on the raw wrench (magnitude or jump rate; latched Stop) -> first-
/// order low-pass -> deadband -> compliant twist proportional to the wrench beyond the deadband,
/// capped -> joint offset through the damped pseudoinverse (or the transpose) of the reference
/// point's Jacobian -> uniform scaling into per-joint limits.
///
/// Why a separate, DDS-free controller: the same code runs in the Reactive DDS component and in
/// closed-loop tests with the Simulator and the path executor, and the control path must not
/// allocate.
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "components/reactive/compliance_params.hpp"
#include "components/reactive/hand_load.hpp"
#include "framework/robotics/model/chain.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::reactive {

/// What the execution should do (ambidex_msgs_ComplianceMode).
enum class ComplianceMode {
  kIdle,   ///< no external force above the deadband: follow the path
  kYield,  ///< a sustained push: hold the path's progress and add the velocity offset
  kStop    ///< a collision: zero velocity; latched until Reset()
};
const char* ToString(ComplianceMode mode);

/// Why the last Update() could not use its input (the output is then Idle, or Stop if latched).
enum class ComplianceError {
  kNone,
  kNonFinite,     ///< a NaN/inf in the wrench, the joint positions or velocities, or the time
  kWrongSize,     ///< joint vectors not of the tree's num_dofs()
  kTimeNotRising  ///< a sample not newer than the previous one
};
const char* ToString(ComplianceError error);

/// What tripped the latched Stop.
enum class StopCause { kNone, kForce, kTorque, kForceRate };
const char* ToString(StopCause cause);

/// The result of one Update(); owned by the controller and overwritten by the next Update().
struct ComplianceOutput {
  ComplianceMode mode = ComplianceMode::kIdle;
  ComplianceError error = ComplianceError::kNone;
  StopCause stop_cause = StopCause::kNone;
  /// Joint velocity offset [rad/s], one per chain joint, within the limits (zero unless Yield).
  Eigen::VectorXd velocity_offset;
  /// The external wrench in the base frame at the reference point: raw and low-passed.
  Wrench6 raw;
  Wrench6 filtered;
  /// The compliant twist before the joint mapping (linear [m/s], angular [rad/s]), base frame.
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  /// |dF/dt| of the raw external force [N/s].
  double force_rate = 0.0;
};

/// One controller per end effector; not thread-safe.
class ComplianceController final {
 public:
  /// A controller for `chain` (its tip is the TCP) with the F/T sensor frame `sensor_link`.
  /// @pre `tree` and `chain` outlive the controller; `chain` is a chain of `tree`.
  /// @throws InputError when the sensor link is unknown, not between the chain's last joint and
  ///   its tip, has no mass below it, or the params are invalid.
  ComplianceController(const model::KinematicTree& tree, const model::Chain& chain,
                       std::string_view sensor_link, ComplianceParams params = {});

  /// Processes one wrench sample.
  /// @param time sample time [s], rising from sample to sample
  /// @param force, torque the sensor reading in the sensor frame (torque about its origin)
  /// @param q believed joint positions of the whole tree (num_dofs())
  /// @param qd believed joint velocities (num_dofs()), or empty: no inertia compensation
  /// @param qdd joint accelerations (num_dofs(), e.g. EstimateServoAcceleration), or empty:
  ///   the centre of mass's acceleration is differenced from qd (lags one sample)
  /// Real-time safe (no allocation). Bad input gives Idle (Stop when latched) and sets error.
  const ComplianceOutput& Update(double time, const Eigen::Vector3d& force,
                                 const Eigen::Vector3d& torque,
                                 const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& qd,
                                 const Eigen::Ref<const Eigen::VectorXd>& qdd = kNoVector);
  /// An empty vector for the optional arguments.
  static const Eigen::VectorXd kNoVector;

  /// Clears the latched Stop, the filter and the history (the next sample is a first sample).
  void Reset();

  /// Sets the object the hand holds (its weight joins the static load); mass 0 releases it.
  /// @param com_in_sensor its centre of mass in the sensor frame; see tcp_in_sensor().
  /// @throws InputError for a negative or non-finite value.
  void SetHeldObject(double mass, const Eigen::Vector3d& com_in_sensor) {
    load_.SetHeldObject(mass, com_in_sensor);
  }
  /// The TCP (chain tip) position in the sensor frame (fixed: the tip lies below the sensor).
  const Eigen::Vector3d& tcp_in_sensor() const { return tcp_in_sensor_; }

  const ComplianceOutput& output() const { return out_; }
  bool stop_latched() const { return stop_latched_; }
  const ComplianceParams& params() const { return params_; }
  const HandLoad& load() const { return load_; }
  const model::Chain& chain() const { return *chain_; }
  /// The effective per-joint offset limits.
  const Eigen::VectorXd& max_joint_velocity() const { return max_joint_velocity_; }

 private:
  void MapToJoints();
  void Idle(ComplianceError error);

  const model::KinematicTree* tree_;
  const model::Chain* chain_;
  ComplianceParams params_;
  HandLoad load_;
  int reference_link_ = -1;
  Eigen::VectorXd max_joint_velocity_;
  Eigen::Vector3d tcp_in_sensor_ = Eigen::Vector3d::Zero();

  // State.
  bool has_previous_ = false;
  bool stop_latched_ = false;
  double previous_time_ = 0.0;
  double above_since_ = -1.0;  ///< time the filtered wrench rose above the deadband; < 0: below
  Eigen::Vector3d previous_raw_force_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_com_velocity_ = Eigen::Vector3d::Zero();
  bool has_com_velocity_ = false;

  // Scratch (allocated once).
  std::vector<Eigen::Isometry3d> poses_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> com_jacobian_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> previous_com_jacobian_;
  Eigen::VectorXd q_chain_ddot_;
  Eigen::VectorXd q_chain_dot_;
  ComplianceOutput out_;
};

}  // namespace ambidex::reactive
