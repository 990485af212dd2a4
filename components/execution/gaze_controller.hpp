#pragma once
/// @file
/// Gaze control of an active head (paper section V: "the active head is moving due to the
/// actuated hip and neck joints"): the neck joints are commanded so that the stereo rig's optical
/// axis points at a gaze point (the hand marker, or a point between the hand and the target, so
/// both stay in view) and the point stays near the image centre while the arm moves.
///
/// Why: with the head fixed, the hand marker leaves the cameras' field of view at the end of some
/// kitchen approaches, and the final visual alignment then waits for frames that never come.
///
/// Only believed quantities go in (the encoder configuration and a point in the believed
/// base_link, from FK or perception); the controller never sees the simulator's truth.
/// Law: the pointing error is the rotation that turns the rig's optical axis (mean of the two
/// cameras' z axes) onto the ray from the rig's centre to the point; once it exceeds a small
/// deadband (until it is inside half of it: hysteresis, the head comes to rest), the error times
/// `gain` is the wanted angular velocity across the optical axis, which damped
/// least squares maps onto the gaze joints (the angular Jacobian projected across the axis; a
/// roll about it does not move the image centre). The result is scaled uniformly into the
/// velocity limits, rate-limited by `max_acceleration` (smooth, no jerks) and finally clamped so
/// that no joint can leave its position limits minus `limit_margin` within one step, decelerating
/// at max_acceleration toward a limit (in the one step that lands on the margin the position
/// limit wins over the rate limit, by less than one more max_acceleration dt) (a joint at its
/// margin gets no command into it, and the others are re-solved without it). Bad input (a NaN or
/// infinite configuration, point or dt, a point nearer than `min_distance` or farther than
/// `max_distance` from the rig) is rejected: the command is zero and Update() says why; it is never
/// commanded. Update() does not allocate.
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::execution {

/// Where the head looks.
enum class GazeMode {
  kFixed,  ///< the head is not commanded (the scene's start pose)
  kHand    ///< the gaze point follows the hand marker (and the target, GazeParams::target_weight)
};

/// Parses "fixed" / "hand". @throws InputError naming `field` otherwise.
GazeMode ParseGazeMode(std::string_view text, std::string_view field = "gaze");

/// Parameters of GazeController.
struct GazeParams {
  /// The commanded joints (at most GazeController::kMaxJoints), on the path from the root to the
  /// cameras. ARMAR-III: the lower neck pitch, the neck yaw and the head tilt (pan and tilt; the
  /// neck roll and the eyes stay where the stereo pair was calibrated).
  std::vector<std::string> joints{"neck_1_pitch", "neck_3_yaw", "head_tilt"};
  std::string left_camera_link = "eye_left_camera";
  std::string right_camera_link = "eye_right_camera";
  /// Angular velocity per radian of pointing error [1/s], > 0.
  double gain = 2.0;
  /// Pointing errors below this are not corrected [rad], >= 0: tracking starts beyond it and
  /// stops inside half of it (no hunting around the centre; 0.01 rad is 6 px at ARMAR-III's
  /// 580 px focal length).
  double deadband = 0.01;
  /// Damping of the least-squares solve [rad/s], > 0.
  double damping = 0.05;
  /// Fraction of each joint's URDF velocity limit, in (0, 1].
  double velocity_scale = 0.5;
  /// Joint acceleration limit [rad/s^2], > 0.
  double max_acceleration = 3.0;
  /// Distance kept from the position limits [rad], >= 0.
  double limit_margin = 0.05;
  /// Accepted distances of the gaze point from the rig's centre [m], 0 < min < max.
  double min_distance = 0.1;
  double max_distance = 5.0;

  /// @throws InputError naming the first bad field.
  void Validate() const;
};

/// What the last Update() did.
enum class GazeResult {
  kTracking,  ///< commanded toward the point (beyond the deadband, until inside half of it)
  kCentred,   ///< the point is centred (within the deadband): decelerating to rest
  kRejected   ///< bad input: zero command (reason())
};

class GazeController final {
 public:
  static constexpr int kMaxJoints = 6;

  /// @pre tree outlives the controller.
  /// @throws InputError naming the parameter (a joint or link the tree does not have, a joint
  ///   that does not move the cameras, a bad value).
  GazeController(const model::KinematicTree& tree, GazeParams params = {});

  /// Forgets the previous command (the rate limit then starts from rest). Real-time safe.
  void Reset();

  /// Decelerates the gaze joints to rest at max_acceleration (the head holds still), into
  /// `velocity`. Real-time safe.
  void Hold(double dt, Eigen::Ref<Eigen::VectorXd> velocity);

  /// One control step: `q` the believed full configuration (tree.num_dofs()), `point` the gaze
  /// point in base_link, `dt` the step [s]. Writes the gaze joints' velocities (size
  /// num_joints(), in joint_names() order) into `velocity`. Real-time safe (no allocation).
  GazeResult Update(double dt, const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Vector3d& point, Eigen::Ref<Eigen::VectorXd> velocity);

  int num_joints() const { return n_; }
  const std::vector<std::string>& joint_names() const { return params_.joints; }
  /// Tree configuration index of each gaze joint.
  const std::array<int, kMaxJoints>& dofs() const { return dofs_; }
  /// Angle between the optical axis and the ray to the point at the last valid Update() [rad].
  double pointing_error() const { return pointing_error_; }
  /// Why the last Update() was rejected ("" otherwise); a string literal.
  const char* reason() const { return reason_; }
  /// The optical axis and the rig's centre in base_link at `q` (for tests). Real-time safe.
  void Rig(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Vector3d& centre,
           Eigen::Vector3d& axis);
  const GazeParams& params() const { return params_; }

 private:
  GazeResult Reject(const char* why, Eigen::Ref<Eigen::VectorXd> velocity);
  double StoppingVelocity(double distance, double dt) const;

  const model::KinematicTree* tree_;
  GazeParams params_;
  int n_ = 0;
  int left_ = -1, right_ = -1;
  std::array<int, kMaxJoints> dofs_{};
  std::array<int, kMaxJoints> joints_{};
  Eigen::Matrix<double, kMaxJoints, 1> lower_, upper_, vmax_, previous_;
  std::vector<Eigen::Isometry3d> poses_;  ///< FK scratch (sized in the constructor)
  double pointing_error_ = 0.0;
  bool tracking_ = false;  ///< beyond the deadband, until inside half of it
  const char* reason_ = "";
};

}  // namespace ambidex::execution
