#include "components/motion_planning/clearance.hpp"

#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "framework/robotics/collision/primitives.hpp"
#include "framework/robotics/scene/scene_loader.hpp"

namespace ambidex::planning {
namespace {

using geometry::Shape;

/// A grown shape holds every point within the distance of the shape (points on random rays out
/// of the surface), and nothing much beyond it along the shape's axes.
TEST(Clearance, AGrownShapeHoldsEveryPointWithinTheDistance) {
  const double d = 0.015;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  for (const Shape& s : {Shape::Box(0.1, 0.2, 0.3), Shape::Cylinder(0.05, 0.2), Shape::Sphere(0.07),
                         Shape::Capsule(0.03, 0.1)}) {
    const Shape grown = Grown(s, d);
    int near = 0;
    for (int i = 0; i < 4000; ++i) {
      const Eigen::Vector3d p = 0.6 * s.BoundingRadius() * Eigen::Vector3d(n(rng), n(rng), n(rng));
      const double dist = collision::PointShapeDistance(p, s, at);
      if (dist <= 0.0 || dist >= d) continue;
      ++near;
      EXPECT_LE(collision::PointShapeDistance(p, grown, at), 1e-12)
          << "a point " << dist << " m from the shape is outside the grown one";
    }
    EXPECT_GT(near, 50);
    // Along an axis the grown surface is exactly d out (no more than needed).
    const Eigen::Vector3d out(0, 0, s.BoundingRadius() + 0.5);
    EXPECT_NEAR(
        collision::PointShapeDistance(out, s, at) - collision::PointShapeDistance(out, grown, at),
        d, 1e-9);
  }
}

TEST(Clearance, OnlyTheBodiesThatAreNotTheTargetGrow) {
  scene::Scene s = scene::LoadScene(AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml");
  const scene::Scene original = s;
  GrowNonTargets(s, 0.02);
  EXPECT_EQ(s.target().shape.shape.size, original.target().shape.shape.size);
  for (std::size_t i = 0; i < s.obstacles.size(); ++i)
    EXPECT_EQ(s.obstacles[i].shape.shape.size, Grown(original.obstacles[i].shape.shape, 0.02).size);
}

/// The planner keeps its clearance: a start 1.5 cm from an obstacle is valid with the 1 cm
/// margin alone and in collision with a 2.5 cm clearance.
TEST(Clearance, ThePlannersCheckerKeepsTheClearanceFromObstacles) {
  scene::Scene s = scene::LoadScene(AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml");
  // A box 1.5 cm below the left hand's lowest point at the start.
  GraspProblemParams p;
  p.eef = "left";
  p.clearance = p.world_margin;
  const GraspPlanningProblem probe(s, p);
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(probe.tree().num_links()));
  probe.tree().ForwardKinematics(Eigen::VectorXd::Zero(probe.tree().num_dofs()), poses);
  const Eigen::Vector3d tcp =
      poses[static_cast<std::size_t>(probe.tree().LinkIndex("hand_left"))].translation();
  scene::Obstacle box{"low_box", {Shape::Box(0.1, 0.1, 0.1), Eigen::Isometry3d::Identity()}, {}};
  box.shape.pose.translation() = tcp + Eigen::Vector3d(0, 0, -0.05 - 0.25);
  s.obstacles.push_back(box);
  // Move it up until the start just clears it by 1.5 cm (the hand's lowest point is unknown
  // here: search with the plain checker).
  double lo = -0.3, hi = 0.3;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    s.obstacles.back().shape.pose.translation().z() = tcp.z() - 0.05 + mid;
    p.clearance = p.world_margin = 0.015;
    const GraspPlanningProblem at(s, p);
    (at.MakeSetup("left").task.state_checker->IsValid(at.MakeSetup("left").task.start) ? lo : hi) =
        mid;
  }
  s.obstacles.back().shape.pose.translation().z() = tcp.z() - 0.05 + lo;
  p.world_margin = 0.01;
  p.clearance = 0.01;
  const GraspPlanningProblem margin_only(s, p);
  EefSetup a = margin_only.MakeSetup("left");
  EXPECT_TRUE(a.task.state_checker->IsValid(a.task.start));
  p.clearance = 0.025;
  const GraspPlanningProblem with_clearance(s, p);
  EefSetup b = with_clearance.MakeSetup("left");
  EXPECT_FALSE(b.task.state_checker->IsValid(b.task.start));
}

TEST(Clearance, AClearanceBelowTheMarginIsBadInput) {
  GraspProblemParams p;
  p.clearance = 0.005;
  EXPECT_THROW(p.Validate(), InputError);
}

TEST(GraspQueryValidate, TimeoutsTheClockCannotHoldAreBadInput) {
  GraspQuery q;
  EXPECT_NO_THROW(q.Validate());
  for (const double bad : {0.0, -1.0, 2e9, std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()}) {
    q.timeout_ms = bad;
    EXPECT_THROW(q.Validate(), InputError) << bad;
  }
}

}  // namespace
}  // namespace ambidex::planning
