// StereoCamera: pinhole projection, field of view, triangulation and its noise behaviour.
#include "components/perception/stereo_camera.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "framework/common/error.hpp"

namespace ambidex::perception {
namespace {

// ARMAR-III-like rig: right camera 0.093 m along the left camera's -y (as in the URDF frames).
StereoCamera ParallelRig() {
  return StereoCamera(CameraIntrinsics{},
                      Eigen::Isometry3d(Eigen::Translation3d(0.0, -0.093, 0.0)));
}

// Verged rig: the right camera is also turned 5 degrees towards the left one.
StereoCamera VergedRig() {
  Eigen::Isometry3d right = Eigen::Isometry3d::Identity();
  right.translate(Eigen::Vector3d(0.01, -0.093, 0.002));
  right.rotate(Eigen::AngleAxisd(0.087, Eigen::Vector3d::UnitX()));
  return StereoCamera(CameraIntrinsics{}, right);
}

TEST(StereoCameraTest, NoiseFreeTriangulationRecoversThePoint) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> lateral(-0.3, 0.3), depth(0.3, 3.0);
  for (const StereoCamera& rig : {ParallelRig(), VergedRig()}) {
    int seen = 0;
    for (int i = 0; i < 500; ++i) {
      const Eigen::Vector3d p(lateral(rng), lateral(rng), depth(rng));
      const auto pixels = rig.Project(p);
      if (!pixels) continue;
      ++seen;
      const auto back = rig.Triangulate(*pixels);
      ASSERT_TRUE(back.has_value());
      EXPECT_LT((*back - p).norm(), 1e-9) << p.transpose();
    }
    EXPECT_GT(seen, 300);  // most of the sampled points are in view: the test checks something
  }
}

TEST(StereoCameraTest, ProjectionFollowsThePinholeModel) {
  const StereoCamera rig = ParallelRig();
  const auto px = rig.ProjectInCamera(Eigen::Vector3d(0.1, -0.05, 1.0));
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->u, 320.0 + 580.0 * 0.1, 1e-12);
  EXPECT_NEAR(px->v, 240.0 - 580.0 * 0.05, 1e-12);
  // In the right camera the point appears shifted by the disparity f b / z along v.
  const auto both = rig.Project(Eigen::Vector3d(0.1, -0.05, 1.0));
  ASSERT_TRUE(both.has_value());
  EXPECT_NEAR(both->right.v - both->left.v, 580.0 * 0.093, 1e-9);
  EXPECT_DOUBLE_EQ(rig.baseline(), 0.093);
}

TEST(StereoCameraTest, PointsBehindTooNearOrOutsideTheFieldOfViewAreNotReported) {
  const StereoCamera rig = ParallelRig();
  EXPECT_FALSE(rig.Project(Eigen::Vector3d(0.0, 0.0, -1.0)));  // behind
  EXPECT_FALSE(rig.Project(Eigen::Vector3d(0.0, 0.0, 0.0)));   // at the centre
  EXPECT_FALSE(rig.Project(Eigen::Vector3d(0.0, 0.0, 0.04)));  // nearer than min_depth
  EXPECT_FALSE(rig.Project(Eigen::Vector3d(0.0, 0.5, 1.0)));   // v = 530 > 480
  EXPECT_FALSE(rig.Project(Eigen::Vector3d(-0.6, 0.0, 1.0)));  // u < 0
  // Half FOV along y is atan(240/580) = 22.5 deg: just inside for the left camera, outside
  // for the right one (0.093 m away along -y, so the point is at y = 0.493 for it): not
  // reported, both cameras must see it.
  const Eigen::Vector3d edge(0.0, 0.40, 1.0);
  EXPECT_TRUE(rig.ProjectInCamera(edge));
  EXPECT_FALSE(rig.Project(edge));
  std::mt19937_64 rng(1);
  EXPECT_FALSE(rig.Observe(Eigen::Vector3d(0.0, 0.0, -1.0), 0.5, rng));
  EXPECT_TRUE(rig.Project(Eigen::Vector3d(0.0, 0.0, 1.0)));
}

// Depth noise of a rectified pair: z = f b / d, so sigma_z = z^2 / (f b) * sigma_d with the
// disparity noise sigma_d = sqrt(2) sigma_px (two independent pixels). It grows with z^2.
TEST(StereoCameraTest, DepthErrorGrowsQuadraticallyWithDepthAsPredicted) {
  const StereoCamera rig = ParallelRig();
  const double sigma_px = 0.5;
  std::mt19937_64 rng(42);
  double previous = 0.0;
  for (double z : {0.5, 1.0, 2.0}) {
    const Eigen::Vector3d p(0.02, -0.04, z);
    double sum_sq = 0.0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
      const auto pixels = rig.Observe(p, sigma_px, rng);
      ASSERT_TRUE(pixels.has_value());
      const auto back = rig.Triangulate(*pixels);
      ASSERT_TRUE(back.has_value());
      sum_sq += std::pow(back->z() - z, 2);
    }
    const double rms = std::sqrt(sum_sq / n);
    const double expected = z * z / (580.0 * 0.093) * std::sqrt(2.0) * sigma_px;
    EXPECT_GT(rms, 0.85 * expected) << "z = " << z;
    EXPECT_LT(rms, 1.15 * expected) << "z = " << z;
    EXPECT_GT(rms, 3.0 * previous);  // doubling the depth roughly quadruples the error
    previous = rms;
  }
}

TEST(StereoCameraTest, ParallelRaysDoNotTriangulate) {
  const StereoCamera rig = ParallelRig();
  // Same pixel in both images of a parallel rig: rays parallel (point at infinity).
  EXPECT_FALSE(rig.Triangulate({{300.0, 200.0}, {300.0, 200.0}}));
  // Disparity of the wrong sign: the rays meet behind the cameras.
  EXPECT_FALSE(rig.Triangulate({{300.0, 250.0}, {300.0, 200.0}}));
}

TEST(StereoCameraTest, SameSeedSameObservations) {
  const StereoCamera rig = VergedRig();
  const Eigen::Vector3d p(0.05, 0.02, 0.8);
  std::mt19937_64 a(5), b(5), c(6);
  const auto pa = rig.Observe(p, 0.5, a), pb = rig.Observe(p, 0.5, b), pc = rig.Observe(p, 0.5, c);
  ASSERT_TRUE(pa && pb && pc);
  EXPECT_EQ(pa->left.u, pb->left.u);
  EXPECT_EQ(pa->right.v, pb->right.v);
  EXPECT_NE(pa->left.u, pc->left.u);
}

TEST(StereoCameraTest, InvalidParametersThrowNamingTheField) {
  const Eigen::Isometry3d right(Eigen::Translation3d(0.1, 0.0, 0.0));
  CameraIntrinsics k;
  k.focal = 0.0;
  EXPECT_THROW(StereoCamera(k, right), InputError);
  k = {};
  k.width = 0;
  EXPECT_THROW(StereoCamera(k, right), InputError);
  k = {};
  k.cx = 700.0;
  EXPECT_THROW(StereoCamera(k, right), InputError);
  try {
    StereoCamera(CameraIntrinsics{}, Eigen::Isometry3d::Identity());
    FAIL() << "coincident cameras accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("coincide"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ambidex::perception
