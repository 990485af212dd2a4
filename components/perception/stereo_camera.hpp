#pragma once
/// @file
/// A calibrated pinhole stereo pair: projection of a 3D point into both images with seeded pixel
/// noise, a field-of-view check, and triangulation of the two pixels back to 3D.
///
/// Why a rig of two arbitrary poses and not a rectified pair with one baseline number: ARMAR-III's
/// eyes verge (joints eye_left / eye_right), so the right camera's pose relative to the left one
/// comes from forward kinematics of the URDF's eye frames and need not be a pure x translation.
/// Triangulation is the midpoint of the shortest segment between the two viewing rays, which is
/// exact for noise-free pixels and well defined for any non-parallel pair.
///
/// Camera frame convention (the `eye_*_camera` links of robots/armar3/armar3.urdf): z is the
/// optical axis (forward), image u grows along +x, image v along +y; pixel (cx, cy) is on the axis.
#include <optional>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ambidex::perception {

/// Intrinsics of one camera (both eyes share them).
struct CameraIntrinsics {
  int width = 640;          ///< image width [px]
  int height = 480;         ///< image height [px]
  double focal = 580.0;     ///< focal length [px] (square pixels)
  double cx = 320.0;        ///< principal point u [px]
  double cy = 240.0;        ///< principal point v [px]
  double min_depth = 0.05;  ///< points nearer than this along the optical axis are not seen [m]
};

/// A pixel position (sub-pixel, continuous).
struct Pixel {
  double u = 0.0;
  double v = 0.0;
};

/// The two pixels of one point seen by both cameras.
struct StereoPixels {
  Pixel left;
  Pixel right;
};

/// A stereo pair: intrinsics plus the pose of the right camera in the left camera's frame.
/// Immutable and cheap to copy; no method allocates.
class StereoCamera final {
 public:
  /// @param intrinsics shared by both cameras.
  /// @param right_in_left pose of the right camera frame in the left camera frame.
  /// @throws InputError when the image size or focal length is not positive, the principal
  ///   point is outside the image, min_depth is negative, or the two camera centres coincide.
  StereoCamera(const CameraIntrinsics& intrinsics, const Eigen::Isometry3d& right_in_left);

  /// Builds the pair from the two camera poses in any common frame (e.g. base_link from FK).
  /// @throws InputError as the constructor.
  static StereoCamera FromPoses(const CameraIntrinsics& intrinsics,
                                const Eigen::Isometry3d& left_pose,
                                const Eigen::Isometry3d& right_pose);

  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  const Eigen::Isometry3d& right_in_left() const { return right_in_left_; }
  /// Distance between the two camera centres [m].
  double baseline() const { return right_in_left_.translation().norm(); }

  /// Projects a point given in one camera's own frame; nullopt when it is nearer than min_depth
  /// (or behind the camera) or its pixel falls outside [0, width) x [0, height).
  std::optional<Pixel> ProjectInCamera(const Eigen::Vector3d& point_in_camera) const;

  /// Projects a point given in the left camera frame into both images, without noise.
  /// @return nullopt unless both cameras see it.
  std::optional<StereoPixels> Project(const Eigen::Vector3d& point_in_left) const;

  /// As Project(), then adds independent Gaussian noise of `pixel_noise_std` [px] to each of
  /// the four pixel coordinates, drawn from `rng`. The visibility decision uses the noise-free
  /// pixels (the point is in the image or not; noise does not make it flicker at the border).
  /// @pre pixel_noise_std >= 0.
  std::optional<StereoPixels> Observe(const Eigen::Vector3d& point_in_left, double pixel_noise_std,
                                      std::mt19937_64& rng) const;

  /// Triangulates two pixels into a point in the left camera frame (midpoint of the shortest
  /// segment between the two viewing rays).
  /// @return nullopt when the rays are (nearly) parallel or the point lies behind a camera.
  std::optional<Eigen::Vector3d> Triangulate(const StereoPixels& pixels) const;

 private:
  CameraIntrinsics intrinsics_;
  Eigen::Isometry3d right_in_left_;
  Eigen::Isometry3d left_in_right_;
};

}  // namespace ambidex::perception
