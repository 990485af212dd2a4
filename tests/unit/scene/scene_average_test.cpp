#include "framework/robotics/scene/scene_average.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace ambidex::scene {
namespace {

Eigen::Isometry3d Pose(double x, double y, double z, double yaw) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

Scene Kitchen(const Eigen::Isometry3d& board, const Eigen::Isometry3d& target) {
  Scene s;
  s.obstacles.push_back({"sideboard", {geometry::Shape::Box(0.5, 1.0, 0.9), board}, {}});
  Object jar;
  jar.name = "jar";
  jar.shape = {geometry::Shape::Box(0.06, 0.06, 0.12), target};
  jar.grasps.push_back({"left", {{"g", Eigen::Isometry3d::Identity(), {}}}, {}});
  s.objects.push_back(jar);
  return s;
}

double AngleBetween(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

TEST(SceneAverage, TheMeanOfNoisyFramesIsCloserToTheTruthThanOneFrame) {
  // 3 mm and 0.5 deg of noise per frame: over 200 trials the mean of 10 frames is nearer the
  // truth than the newest frame alone, by about the square root of 10.
  const Eigen::Isometry3d board = Pose(0.7, 0.0, 0.45, 0.0), target = Pose(0.55, 0.1, 0.96, 0.4);
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, 0.003), angle(0.0, 0.009);
  const auto jitter = [&](const Eigen::Isometry3d& p) {
    Eigen::Isometry3d q = p;
    q.translation() += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    q.linear() = q.linear() * Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitX()) *
                 Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ());
    return q;
  };
  std::vector<double> one, mean, one_angle, mean_angle;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Scene> frames;
    for (int f = 0; f < 10; ++f)
      frames.push_back(Kitchen(jitter(board), jitter(target)));
    std::vector<const Scene*> view;
    for (const Scene& f : frames)
      view.push_back(&f);
    const Scene avg = AverageBodyPoses(view);
    one.push_back((frames.back().target().shape.pose.translation() - target.translation()).norm());
    mean.push_back((avg.target().shape.pose.translation() - target.translation()).norm());
    one_angle.push_back(AngleBetween(frames.back().target().shape.pose, target));
    mean_angle.push_back(AngleBetween(avg.target().shape.pose, target));
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  EXPECT_LT(median(mean), 0.45 * median(one));
  EXPECT_LT(median(mean_angle), 0.45 * median(one_angle));
}

TEST(SceneAverage, BodiesAreMatchedByNameAndOnlyTheNewestFramesBodiesAreKept) {
  Scene older = Kitchen(Pose(0.70, 0.0, 0.45, 0.0), Pose(0.50, 0.10, 0.96, 0.2));
  older.obstacles.push_back({"gone", {geometry::Shape::Box(0.1, 0.1, 0.1), Pose(1, 1, 1, 0)}, {}});
  Scene newest = Kitchen(Pose(0.72, 0.0, 0.45, 0.0), Pose(0.52, 0.10, 0.96, 0.4));
  // The same rotation written with the opposite quaternion sign must not cancel out.
  Scene flipped = newest;
  Eigen::Quaterniond q(newest.target().shape.pose.linear());
  q.coeffs() = -q.coeffs();
  flipped.objects[0].shape.pose.linear() = q.toRotationMatrix();
  newest.obstacles.push_back({"new", {geometry::Shape::Box(0.1, 0.1, 0.1), Pose(2, 0, 0, 0)}, {}});
  const std::vector<const Scene*> frames = {&older, &flipped, &newest};
  const Scene avg = AverageBodyPoses(frames);
  ASSERT_EQ(avg.obstacles.size(), 2u);  // sideboard and new; "gone" only in an older frame
  EXPECT_EQ(avg.obstacles[1].name, "new");
  EXPECT_TRUE(avg.obstacles[1].shape.pose.isApprox(Pose(2, 0, 0, 0)));
  EXPECT_NEAR(avg.obstacles[0].shape.pose.translation().x(), (0.70 + 0.72 + 0.72) / 3, 1e-12);
  EXPECT_NEAR(avg.target().shape.pose.translation().x(), (0.50 + 0.52 + 0.52) / 3, 1e-12);
  const double yaw = Eigen::AngleAxisd(avg.target().shape.pose.linear()).angle();
  EXPECT_GT(yaw, 0.2);
  EXPECT_LT(yaw, 0.4);
  EXPECT_EQ(avg.target().grasps.size(), 1u);
  // One frame: that frame.
  const std::vector<const Scene*> single = {&newest};
  EXPECT_TRUE(AverageBodyPoses(single).target().shape.pose.isApprox(newest.target().shape.pose));
}

}  // namespace
}  // namespace ambidex::scene
