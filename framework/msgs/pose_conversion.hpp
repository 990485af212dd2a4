#pragma once
/// @file
/// Conversions between the Pose message (common.idl: position in metres, unit quaternion in the
/// order x, y, z, w) and Eigen::Isometry3d, written once for every component and tool.
///
/// Why a separate header: messages.hpp is included by code that has no Eigen (the transport and
/// the codec), so the Eigen-typed helpers live here, header-only, and cost nothing to the
/// framework library. The message's quaternion order (x, y, z, w) differs from Eigen's
/// constructor order (w, x, y, z); that swap is the mistake this helper exists to make once.
#include <cmath>

#include <Eigen/Geometry>

#include "framework/msgs/common.h"

namespace ambidex::msgs {

/// Tolerance on |q| - 1 that PoseIsValid() accepts (a pose that went through float printing or
/// a hand-written YAML file is not exactly normalized).
inline constexpr double kUnitQuaternionTolerance = 1e-3;

/// True when every component of the pose is finite.
inline bool PoseIsFinite(const ambidex_msgs_Pose& pose) {
  for (double v : pose.position)
    if (!std::isfinite(v)) return false;
  for (double v : pose.orientation)
    if (!std::isfinite(v)) return false;
  return true;
}

/// The norm of the pose's quaternion (1 for a valid pose).
inline double QuaternionNorm(const ambidex_msgs_Pose& pose) {
  const double* o = pose.orientation;
  return std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2] + o[3] * o[3]);
}

/// True when the pose is finite and its quaternion is a unit quaternion within `tolerance`.
inline bool PoseIsValid(const ambidex_msgs_Pose& pose,
                        double tolerance = kUnitQuaternionTolerance) {
  return PoseIsFinite(pose) && std::abs(QuaternionNorm(pose) - 1.0) <= tolerance;
}

/// Converts a Pose message to a rigid transform; the quaternion is normalized.
/// @pre PoseIsFinite(pose) and QuaternionNorm(pose) > 0 (check with PoseIsValid() where the
///   pose comes from outside; a zero quaternion gives a non-finite rotation).
inline Eigen::Isometry3d ToIsometry(const ambidex_msgs_Pose& pose) {
  const double* o = pose.orientation;
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(o[3], o[0], o[1], o[2]).normalized().toRotationMatrix();
  out.translation() = Eigen::Vector3d(pose.position[0], pose.position[1], pose.position[2]);
  return out;
}

/// Writes a rigid transform into a Pose message (the rotation part must be a rotation).
inline void FromIsometry(const Eigen::Isometry3d& transform, ambidex_msgs_Pose& out) {
  const Eigen::Quaterniond q(transform.linear());
  for (int k = 0; k < 3; ++k)
    out.position[k] = transform.translation()[k];
  out.orientation[0] = q.x();
  out.orientation[1] = q.y();
  out.orientation[2] = q.z();
  out.orientation[3] = q.w();
}

/// The Pose message of a rigid transform.
inline ambidex_msgs_Pose ToPoseMessage(const Eigen::Isometry3d& transform) {
  ambidex_msgs_Pose out{};
  FromIsometry(transform, out);
  return out;
}

}  // namespace ambidex::msgs
