#include "components/perception/stereo_head.hpp"

#include <cmath>

#include <fmt/format.h>

#include "framework/common/error.hpp"

namespace ambidex::perception {

StereoHead::StereoHead(const model::KinematicTree& tree, const StereoHeadParams& params)
    : tree_(&tree),
      params_(params),
      left_(tree.LinkIndex(params.left_camera_link)),
      right_(tree.LinkIndex(params.right_camera_link)),
      true_poses_(tree.num_links(), Eigen::Isometry3d::Identity()),
      believed_poses_(tree.num_links(), Eigen::Isometry3d::Identity()),
      rng_(params.seed) {
  if (!std::isfinite(params.pixel_noise_std) || params.pixel_noise_std < 0.0) {
    throw InputError(
        fmt::format("stereo head: pixel_noise_std must be >= 0 (got {})", params.pixel_noise_std));
  }
  if (left_ == right_) throw InputError("stereo head: left and right camera links are the same");
  // Validates the intrinsics once (the rig is rebuilt on every Update()).
  StereoCamera(params.intrinsics, Eigen::Isometry3d(Eigen::Translation3d(0.1, 0.0, 0.0)));
}

void StereoHead::Update(const Eigen::Ref<const Eigen::VectorXd>& q_true,
                        const Eigen::Ref<const Eigen::VectorXd>& q_believed) {
  const auto n = tree_->num_dofs();
  if (q_true.size() != n || q_believed.size() != n) {
    throw InputError(fmt::format("stereo head: joint vectors must have {} entries (got {} and {})",
                                 n, q_true.size(), q_believed.size()));
  }
  tree_->ForwardKinematics(q_true, true_poses_);
  tree_->ForwardKinematics(q_believed, believed_poses_);
  true_rig_.emplace(
      StereoCamera::FromPoses(params_.intrinsics, true_poses_[left_], true_poses_[right_]));
  if (params_.stereo_from_encoders) {
    believed_rig_.emplace(StereoCamera::FromPoses(params_.intrinsics, believed_poses_[left_],
                                                  believed_poses_[right_]));
  } else {
    believed_rig_.emplace(*true_rig_);  // the calibrated stereo extrinsics
  }
}

std::optional<Eigen::Vector3d> StereoHead::ObservePoint(const Eigen::Vector3d& true_point_in_base,
                                                        int mount_link) {
  if (!true_rig_) throw InputError("stereo head: ObservePoint() before Update()");
  // Before the noise draw, so an occluded point consumes no noise (as one out of view).
  if (occlusion_ != nullptr && (occlusion_->Blocked(true_poses_[left_].translation(),
                                                    true_point_in_base, true_poses_, mount_link) ||
                                occlusion_->Blocked(true_poses_[right_].translation(),
                                                    true_point_in_base, true_poses_, mount_link))) {
    return std::nullopt;
  }
  const Eigen::Vector3d in_true_left = true_poses_[left_].inverse() * true_point_in_base;
  const auto pixels = true_rig_->Observe(in_true_left, params_.pixel_noise_std, rng_);
  if (!pixels) return std::nullopt;
  const auto in_believed_left = believed_rig_->Triangulate(*pixels);
  if (!in_believed_left) return std::nullopt;
  return (believed_poses_[left_] * *in_believed_left).eval();
}

}  // namespace ambidex::perception
