// framework/msgs/pose_conversion.hpp: the one Pose message <-> Eigen::Isometry3d mapping used by
// the planning component's scene message, the execution component and `ambidex demo`.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "framework/msgs/pose_conversion.hpp"

namespace ambidex::msgs {
namespace {

ambidex_msgs_Pose MakePose(double x, double y, double z, double qx, double qy, double qz,
                           double qw) {
  ambidex_msgs_Pose p{};
  p.position[0] = x;
  p.position[1] = y;
  p.position[2] = z;
  p.orientation[0] = qx;
  p.orientation[1] = qy;
  p.orientation[2] = qz;
  p.orientation[3] = qw;
  return p;
}

TEST(PoseConversionTest, TheMessageQuaternionIsReadInTheOrderXyzw) {
  // 90 deg about z: (x, y, z, w) = (0, 0, sin 45, cos 45) maps the x axis onto the y axis.
  const double s = std::sqrt(0.5);
  const Eigen::Isometry3d t = ToIsometry(MakePose(1.0, 2.0, 3.0, 0.0, 0.0, s, s));
  EXPECT_TRUE((t.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(1.0, 2.0, 3.0)));
  // A point is rotated, then translated.
  EXPECT_TRUE((t * Eigen::Vector3d(1.0, 0.0, 0.0)).isApprox(Eigen::Vector3d(1.0, 3.0, 3.0), 1e-12));
}

TEST(PoseConversionTest, ANonUnitQuaternionIsNormalizedIntoARotation) {
  const Eigen::Isometry3d t = ToIsometry(MakePose(0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 2.0));
  EXPECT_NEAR((t.linear().transpose() * t.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0,
              1e-12);
  EXPECT_NEAR(t.linear().determinant(), 1.0, 1e-12);
  // 90 deg about y: z goes to x.
  EXPECT_TRUE((t.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
}

TEST(PoseConversionTest, AnIsometryRoundTripsThroughTheMessage) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()) *
                Eigen::AngleAxisd(-2.9, Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(-0.25, 0.5, 1.125);
  const ambidex_msgs_Pose p = ToPoseMessage(t);
  EXPECT_TRUE(PoseIsValid(p));
  EXPECT_NEAR(QuaternionNorm(p), 1.0, 1e-12);
  EXPECT_TRUE(ToIsometry(p).isApprox(t, 1e-12));
  ambidex_msgs_Pose q{};
  FromIsometry(t, q);
  for (int k = 0; k < 4; ++k)
    EXPECT_EQ(q.orientation[k], p.orientation[k]);
}

TEST(PoseConversionTest, ValidityRejectsNonFiniteComponentsAndNonUnitQuaternions) {
  EXPECT_TRUE(PoseIsValid(MakePose(0, 0, 0, 0, 0, 0, 1)));
  EXPECT_TRUE(PoseIsValid(MakePose(0, 0, 0, 0, 0, 0, 1.0 + 0.5 * kUnitQuaternionTolerance)));
  EXPECT_FALSE(PoseIsValid(MakePose(0, 0, 0, 0, 0, 0, 1.0 + 2.0 * kUnitQuaternionTolerance)));
  EXPECT_FALSE(PoseIsValid(MakePose(0, 0, 0, 0, 0, 0, 0)));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(PoseIsFinite(MakePose(nan, 0, 0, 0, 0, 0, 1)));
  EXPECT_FALSE(PoseIsFinite(MakePose(0, 0, inf, 0, 0, 0, 1)));
  EXPECT_FALSE(PoseIsFinite(MakePose(0, 0, 0, 0, nan, 0, 1)));
  EXPECT_FALSE(PoseIsValid(MakePose(0, 0, 0, 0, 0, 0, inf)));
  EXPECT_TRUE(PoseIsFinite(MakePose(0, 0, 0, 0, 0, 0, 5)));
}

}  // namespace
}  // namespace ambidex::msgs
