#pragma once
/// @file
/// The robot's head stereo pair seen twice: where the eye cameras TRULY are (forward kinematics
/// of the true joint angles) and where the robot BELIEVES they are (forward kinematics of its
/// encoder readings, offsets included). A point of the true world is projected through the true
/// cameras, with pixel noise, then triangulated and placed in base_link through the believed
/// cameras. This is how the perceived world drifts from the truth on ARMAR-III (docs/topics.md,
/// "Belief and truth"): an error of the neck encoders moves every perceived point by
/// the same rigid error transform, which the paper's visual correction (V-E) relies on, since the
/// marker-to-object vector is affected only by its rotation part. The stereo extrinsics (right
/// camera in the left one) are calibrated, not read from the eye encoders (see
/// StereoHeadParams::stereo_from_encoders), so triangulation itself is exact up to pixel noise.
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "components/perception/self_occlusion.hpp"
#include "components/perception/stereo_camera.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::perception {

/// Parameters of StereoHead.
struct StereoHeadParams {
  CameraIntrinsics intrinsics;
  std::string left_camera_link = "eye_left_camera";    ///< URDF link of the left camera frame
  std::string right_camera_link = "eye_right_camera";  ///< URDF link of the right camera frame
  double pixel_noise_std = 0.5;  ///< Gaussian noise on every pixel coordinate [px], >= 0
  /// Where the believed rig's right-camera-in-left-camera pose (the stereo extrinsics that
  /// triangulation uses) comes from. false (default): from the stereo calibration, i.e. the two
  /// cameras' true relative pose, as on ARMAR-III, whose eyes stay where the pair was
  /// calibrated; the eye encoders then only place the left camera in base_link (a rigid error
  /// of the whole perceived world, like a neck offset). true: from the eye encoders as well, so
  /// an eye_left / eye_right offset is a vergence error that scales every depth (about 13 cm at
  /// 1.3 m for 0.6 deg), which no calibrated stereo system has.
  bool stereo_from_encoders = false;
  std::uint64_t seed = 1;  ///< seed of the pixel (and orientation) noise stream
};

/// True and believed stereo head of one robot. Not thread-safe (owns the noise stream).
class StereoHead final {
 public:
  /// @pre `tree` outlives this object.
  /// @throws InputError when a camera link is unknown, pixel_noise_std is negative or not
  ///   finite, or the intrinsics are invalid (see StereoCamera).
  StereoHead(const model::KinematicTree& tree, const StereoHeadParams& params);

  /// Recomputes both sets of link poses and both stereo rigs.
  /// @param q_true the true joint angles (the simulator's truth), size tree.num_dofs().
  /// @param q_believed the robot's belief (encoder readings), size tree.num_dofs().
  /// @throws InputError when a vector has the wrong size or the two cameras coincide.
  /// Does not allocate.
  void Update(const Eigen::Ref<const Eigen::VectorXd>& q_true,
              const Eigen::Ref<const Eigen::VectorXd>& q_believed);

  /// Observes one point of the true world (given in the TRUE base_link frame): true projection
  /// into both images with noise, triangulation, then expressed in base_link through the
  /// BELIEVED left camera pose.
  /// @pre Update() was called.
  /// @return nullopt when either camera does not see the point (behind, too near, outside the
  ///   image, hidden by a robot link when an occlusion model is set) or triangulation fails.
  /// @param mount_link the link the point is fixed to (a hand marker's link), which then never
  ///   occludes it; -1 for points of the world.
  std::optional<Eigen::Vector3d> ObservePoint(const Eigen::Vector3d& true_point_in_base,
                                              int mount_link = -1);

  /// Makes ObservePoint drop points that the robot's own links hide from either TRUE camera
  /// (nullptr: no occlusion, the default). @pre `occlusion` outlives this head or is reset.
  void set_occlusion(const SelfOcclusion* occlusion) { occlusion_ = occlusion; }
  const SelfOcclusion* occlusion() const { return occlusion_; }

  /// Link poses in base_link for the true and the believed configuration (after Update()).
  std::span<const Eigen::Isometry3d> true_poses() const { return true_poses_; }
  std::span<const Eigen::Isometry3d> believed_poses() const { return believed_poses_; }
  /// Left camera pose in base_link, true and believed.
  const Eigen::Isometry3d& true_left_camera() const { return true_poses_[left_]; }
  const Eigen::Isometry3d& believed_left_camera() const { return believed_poses_[left_]; }

  const model::KinematicTree& tree() const { return *tree_; }
  const StereoHeadParams& params() const { return params_; }
  /// The noise stream (shared by everything observed through this head, for one seed).
  std::mt19937_64& rng() { return rng_; }

 private:
  const model::KinematicTree* tree_;
  StereoHeadParams params_;
  int left_ = -1;
  int right_ = -1;
  std::vector<Eigen::Isometry3d> true_poses_;
  std::vector<Eigen::Isometry3d> believed_poses_;
  std::optional<StereoCamera> true_rig_;
  std::optional<StereoCamera> believed_rig_;
  std::mt19937_64 rng_;
  const SelfOcclusion* occlusion_ = nullptr;
};

}  // namespace ambidex::perception
