#include "components/perception/stereo_camera.hpp"

#include <cmath>
#include <string>

#include "framework/common/error.hpp"

namespace ambidex::perception {

namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw InputError("stereo camera: " + what);
}

/// Unit-less ray direction (z = 1) of a pixel in its camera frame.
Eigen::Vector3d Ray(const CameraIntrinsics& k, const Pixel& p) {
  return {(p.u - k.cx) / k.focal, (p.v - k.cy) / k.focal, 1.0};
}

}  // namespace

StereoCamera::StereoCamera(const CameraIntrinsics& intrinsics,
                           const Eigen::Isometry3d& right_in_left)
    : intrinsics_(intrinsics),
      right_in_left_(right_in_left),
      left_in_right_(right_in_left.inverse()) {
  const CameraIntrinsics& k = intrinsics_;
  Require(k.width > 0 && k.height > 0, "image width and height must be positive");
  Require(std::isfinite(k.focal) && k.focal > 0.0, "focal length must be positive");
  Require(k.cx >= 0.0 && k.cx < k.width && k.cy >= 0.0 && k.cy < k.height,
          "principal point (cx, cy) must lie inside the image");
  Require(std::isfinite(k.min_depth) && k.min_depth >= 0.0, "min_depth must be >= 0");
  Require(right_in_left_.translation().norm() > 1e-9, "the two camera centres coincide");
}

StereoCamera StereoCamera::FromPoses(const CameraIntrinsics& intrinsics,
                                     const Eigen::Isometry3d& left_pose,
                                     const Eigen::Isometry3d& right_pose) {
  return StereoCamera(intrinsics, left_pose.inverse() * right_pose);
}

std::optional<Pixel> StereoCamera::ProjectInCamera(const Eigen::Vector3d& p) const {
  const CameraIntrinsics& k = intrinsics_;
  if (!(p.z() > 0.0) || p.z() < k.min_depth) return std::nullopt;
  const Pixel px{k.focal * p.x() / p.z() + k.cx, k.focal * p.y() / p.z() + k.cy};
  if (!(px.u >= 0.0 && px.u < k.width && px.v >= 0.0 && px.v < k.height)) return std::nullopt;
  return px;
}

std::optional<StereoPixels> StereoCamera::Project(const Eigen::Vector3d& point_in_left) const {
  const auto left = ProjectInCamera(point_in_left);
  if (!left) return std::nullopt;
  const auto right = ProjectInCamera(left_in_right_ * point_in_left);
  if (!right) return std::nullopt;
  return StereoPixels{*left, *right};
}

std::optional<StereoPixels> StereoCamera::Observe(const Eigen::Vector3d& point_in_left,
                                                  double pixel_noise_std,
                                                  std::mt19937_64& rng) const {
  auto pixels = Project(point_in_left);
  if (!pixels || pixel_noise_std <= 0.0) return pixels;
  std::normal_distribution<double> noise(0.0, pixel_noise_std);
  pixels->left.u += noise(rng);
  pixels->left.v += noise(rng);
  pixels->right.u += noise(rng);
  pixels->right.v += noise(rng);
  return pixels;
}

std::optional<Eigen::Vector3d> StereoCamera::Triangulate(const StereoPixels& pixels) const {
  // Ray 1: o1 + s d1 (left frame, o1 = 0); ray 2: o2 + t d2. Minimise |o1 + s d1 - o2 - t d2|.
  const Eigen::Vector3d d1 = Ray(intrinsics_, pixels.left);
  const Eigen::Vector3d d2 = right_in_left_.linear() * Ray(intrinsics_, pixels.right);
  const Eigen::Vector3d o2 = right_in_left_.translation();
  const double a = d1.dot(d1), b = d1.dot(d2), c = d2.dot(d2);
  const double d = d1.dot(o2), e = d2.dot(o2);
  const double det = a * c - b * b;
  if (!(det > 1e-12 * a * c)) return std::nullopt;  // parallel rays
  const double s = (d * c - b * e) / det;
  const double t = (b * d - a * e) / det;
  if (s <= 0.0 || t <= 0.0) return std::nullopt;  // behind a camera
  return (0.5 * (s * d1 + (o2 + t * d2))).eval();
}

}  // namespace ambidex::perception
