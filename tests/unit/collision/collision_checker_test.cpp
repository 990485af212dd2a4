#include "framework/robotics/collision/collision_checker.hpp"

#include <random>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "framework/common/error.hpp"
#include "tests/unit/collision/small_arm.hpp"

namespace ambidex::collision {
namespace {

using geometry::PlacedShape;
using geometry::Shape;

using testing::At;

/// Four links: a box, a capsule, a cylinder + sphere (two shapes, offset from the link origin),
/// and a link without shapes; plus a fifth link with a box.
RobotCollisionModel TestRobot() {
  RobotCollisionModel m;
  m.num_links = 5;
  m.shapes.push_back({0, {Shape::Box(0.2, 0.1, 0.1), At(0.1, 0, 0)}});
  m.shapes.push_back({1, {Shape::Capsule(0.03, 0.2), At(0, 0, 0.1)}});
  m.shapes.push_back({2, {Shape::Cylinder(0.04, 0.15), At(0.05, 0, 0)}});
  m.shapes.push_back({2, {Shape::Sphere(0.05), At(0.2, 0.05, 0)}});
  m.shapes.push_back({4, {Shape::Box(0.05, 0.08, 0.12), At(0, 0, 0)}});
  m.link_names = {"l0", "l1", "l2", "l3", "l4"};
  return m;
}

CollisionWorld TestWorld() {
  CollisionWorld w;
  w.AddObstacle("table", {Shape::Box(1.0, 1.0, 0.1), At(0.5, 0, -0.3)});
  w.AddObstacle("ball", {Shape::Sphere(0.08), At(0.4, 0.3, 0.1)});
  w.AddObstacle("jar", {Shape::Cylinder(0.04, 0.2), At(0.6, -0.3, 0.0)});
  w.AddObject("target", {Shape::Box(0.06, 0.11, 0.18), At(0.5, 0, 0.0)});
  w.AddObstacle("bar", {Shape::Capsule(0.02, 0.5), At(0.3, 0, 0.3)});
  return w;
}

Eigen::Isometry3d RandomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> x(-0.1, 0.8), y(-0.45, 0.45), z(-0.3, 0.35), u(-1, 1);
  Eigen::Isometry3d p = At(x(rng), y(rng), z(rng));
  p.linear() =
      Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng) + 1e-3).normalized().toRotationMatrix();
  return p;
}

/// Link i at (3 + i, 3, 3): far from the world and from each other.
std::vector<Eigen::Isometry3d> Spread() {
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < 5; ++i)
    poses.push_back(At(3.0 + i, 3, 3));
  return poses;
}

using PairKey = std::tuple<int, std::size_t, std::size_t>;

/// Every colliding pair by testing all shape pairs exactly, without any bounding volume (a shape
/// the checker allows to touch a body, alone or with its whole link, is not tested against it).
std::set<PairKey> BruteForce(const RobotCollisionModel& m, const CollisionWorld& w,
                             const std::vector<Eigen::Isometry3d>& poses,
                             const CollisionCheckerParams& p, const CollisionChecker& checker) {
  std::set<PairKey> hits;
  std::vector<std::size_t> in_link(m.num_links, 0);  // index of a shape within its link
  for (const LinkShape& a : m.shapes) {
    const std::size_t index = in_link[a.link]++;
    const Eigen::Isometry3d pa = poses[a.link] * a.shape.pose;
    for (std::size_t b = 0; b < w.size(); ++b) {
      if (checker.shape_touch_allowed(a.link, index, b)) continue;
      if (ShapesIntersect(a.shape.shape, pa, w.bodies()[b].shape.shape, w.bodies()[b].shape.pose,
                          p.world_margin, p.convex)) {
        hits.insert({1, a.link, b});
      }
    }
    for (const LinkShape& c : m.shapes) {
      if (c.link <= a.link) continue;
      bool ignored = false;
      for (auto [i, j] : m.ignored_pairs)
        ignored = ignored || (std::min(i, j) == a.link && std::max(i, j) == c.link);
      if (ignored) continue;
      if (ShapesIntersect(a.shape.shape, pa, c.shape.shape, poses[c.link] * c.shape.pose,
                          p.self_margin, p.convex)) {
        hits.insert({2, a.link, c.link});
      }
    }
  }
  return hits;
}

std::set<PairKey> Keys(const std::vector<CollisionPair>& pairs) {
  std::set<PairKey> keys;
  for (const CollisionPair& c : pairs)
    keys.insert({c.kind == CollisionKind::kWorld ? 1 : 2, c.link, c.other});
  return keys;
}

// The broad phase (link spheres, body spheres, sphere-vs-shape distances) never drops a pair that
// the exact test finds colliding, with and without margins, on random configurations; with a
// whole link (l4) and one shape of a two-shape link (l2's cylinder) allowed to touch the target.
// FreeTime and FirstCollidingState give InCollision's answer.
TEST(CollisionChecker, BroadPhaseNeverRejectsACollidingPair) {
  for (double margin : {0.0, 0.02}) {
    CollisionCheckerParams params;
    params.world_margin = margin;
    params.self_margin = margin / 2;
    RobotCollisionModel model = TestRobot();
    model.ignored_pairs = {{1, 0}};
    CollisionChecker checker(model, TestWorld(), params);
    checker.AllowTouch(4, 3);
    checker.AllowShapeTouch(2, 0, 3);
    std::mt19937 rng(7);
    std::vector<Eigen::Isometry3d> poses(5);
    const std::vector<double> speed(5, 1.0);
    int colliding = 0, free = 0;
    for (int i = 0; i < 5000; ++i) {
      for (auto& p : poses)
        p = RandomPose(rng);
      const std::set<PairKey> expected = BruteForce(model, checker.world(), poses, params, checker);
      ASSERT_EQ(Keys(checker.AllCollisions(poses)), expected) << "configuration " << i;
      ASSERT_EQ(checker.InCollision(poses), !expected.empty()) << "configuration " << i;
      ASSERT_EQ(checker.FreeTime(poses, speed, 0.1) < 0.0, !expected.empty()) << i;
      ASSERT_EQ(checker.FirstCollidingState(poses, 1), expected.empty() ? 1u : 0u) << i;
      (expected.empty() ? free : colliding)++;
    }
    EXPECT_GT(colliding, 500);
    EXPECT_GT(free, 500);
  }
}

TEST(CollisionChecker, IgnoredPairsAreNotSelfChecked) {
  std::vector<Eigen::Isometry3d> poses = Spread();
  poses[0] = At(2, 2, 2);
  poses[1] = At(2.15, 2, 1.95);  // capsule of l1 inside the box of l0
  CollisionChecker all(TestRobot(), TestWorld());
  const CollisionPair hit = all.FirstCollision(poses);
  EXPECT_EQ(hit.kind, CollisionKind::kSelf);
  EXPECT_EQ(all.Describe(hit), "link 'l0' vs link 'l1'");
  RobotCollisionModel model = TestRobot();
  model.ignored_pairs = {{1, 0}};  // either order
  CollisionChecker ignoring(model, TestWorld());
  EXPECT_FALSE(ignoring.InCollision(poses));
  // Links with shapes: 0, 1, 2, 4 -> 6 pairs, one ignored.
  EXPECT_EQ(all.self_pairs().size(), 6u);
  EXPECT_EQ(ignoring.self_pairs().size(), 5u);
  CollisionCheckerParams no_self;
  no_self.check_self = false;
  CollisionChecker world_only(TestRobot(), TestWorld(), no_self);
  EXPECT_FALSE(world_only.InCollision(poses));
}

TEST(CollisionChecker, AllowedTouchOnlyForTheNamedLinkAndBody) {
  CollisionChecker checker(TestRobot(), TestWorld());
  const std::size_t target = *checker.world().Find("target");
  std::vector<Eigen::Isometry3d> poses = Spread();
  poses[4] = At(0.5, 0.0, 0.05);  // the hand box inside the target
  EXPECT_TRUE(checker.InCollision(poses));
  EXPECT_EQ(checker.Describe(checker.FirstCollision(poses)), "link 'l4' vs body 'target'");
  const std::size_t hand[] = {4};
  checker.AllowTouch(hand, target);
  EXPECT_TRUE(checker.touch_allowed(4, target));
  EXPECT_FALSE(checker.InCollision(poses));
  poses[2] = At(0.45, -0.05, 0.0);  // l2's cylinder overlaps the target: not allowed
  EXPECT_TRUE(checker.InCollision(poses));
  EXPECT_EQ(checker.Describe(checker.FirstCollision(poses)), "link 'l2' vs body 'target'");
  poses[2] = Spread()[2];
  poses[4] = At(0.6, -0.3, 0.0);  // the hand in the jar: touching an obstacle is never allowed
  EXPECT_TRUE(checker.InCollision(poses));
  poses[4] = At(0.5, 0.0, 0.05);
  checker.ClearAllowedTouches();
  EXPECT_TRUE(checker.InCollision(poses));
  EXPECT_THROW(checker.AllowTouch(5, target), InputError);
}

// AllowShapeTouch lets one shape of a link touch a body while the link's other shapes may not;
// allowing every shape of the link is AllowTouch of the link.
TEST(CollisionChecker, ShapeTouchAllowsOnlyThatShapeOfTheLink) {
  CollisionChecker checker(TestRobot(), TestWorld());
  const std::size_t target = *checker.world().Find("target");
  std::vector<Eigen::Isometry3d> poses = Spread();
  // l2: a cylinder at x + 0.05 (shape 0) and a sphere at x + 0.2, y + 0.05 (shape 1). With the
  // link at x = 0.45 the cylinder is inside the target (x 0.47..0.53) and the sphere is not.
  poses[2] = At(0.45, 0.0, 0.0);
  EXPECT_TRUE(checker.InCollision(poses));
  checker.AllowShapeTouch(2, 0, target);
  EXPECT_TRUE(checker.shape_touch_allowed(2, 0, target));
  EXPECT_FALSE(checker.shape_touch_allowed(2, 1, target));
  EXPECT_FALSE(checker.touch_allowed(2, target));
  EXPECT_FALSE(checker.InCollision(poses));
  EXPECT_GE(checker.FreeTime(poses, std::vector<double>(5, 1.0), 0.1), 0.0);
  // The sphere (shape 1) inside the target: its contact is not allowed.
  poses[2] = At(0.3, -0.05, 0.0);
  EXPECT_TRUE(checker.InCollision(poses));
  EXPECT_EQ(checker.Describe(checker.FirstCollision(poses)), "link 'l2' vs body 'target'");
  EXPECT_LT(checker.FreeTime(poses, std::vector<double>(5, 1.0), 0.1), 0.0);
  // Only that body: the cylinder in the jar still collides.
  poses[2] = At(0.55, -0.3, 0.0);
  EXPECT_TRUE(checker.InCollision(poses));
  // Both shapes allowed: the whole link may touch.
  checker.AllowShapeTouch(2, 1, target);
  EXPECT_TRUE(checker.touch_allowed(2, target));
  // Forbidding the link forbids its shapes again.
  checker.AllowTouch(2, target, false);
  EXPECT_FALSE(checker.shape_touch_allowed(2, 0, target));
  poses[2] = At(0.45, 0.0, 0.0);
  EXPECT_TRUE(checker.InCollision(poses));
  checker.AllowShapeTouch(2, 0, target);
  checker.ClearAllowedTouches();
  EXPECT_TRUE(checker.InCollision(poses));
  EXPECT_THROW(checker.AllowShapeTouch(2, 2, target), InputError);  // l2 has two shapes
  EXPECT_THROW(checker.AllowShapeTouch(3, 0, target), InputError);  // l3 has none
  EXPECT_THROW(checker.AllowShapeTouch(2, 0, 9), InputError);
}

TEST(CollisionChecker, SafetyMarginsInflateRobotWorldAndSelfSeparately) {
  std::vector<Eigen::Isometry3d> poses = Spread();
  // The l4 box (x half 0.025) 1 cm beside the ball (radius 0.08, at 0.4, 0.3, 0.1).
  poses[4] = At(0.4 - 0.08 - 0.025 - 0.01, 0.3, 0.1);
  CollisionCheckerParams p;
  EXPECT_FALSE(CollisionChecker(TestRobot(), TestWorld(), p).InCollision(poses));
  p.world_margin = 0.015;
  EXPECT_TRUE(CollisionChecker(TestRobot(), TestWorld(), p).InCollision(poses));
  p.world_margin = 0.005;
  EXPECT_FALSE(CollisionChecker(TestRobot(), TestWorld(), p).InCollision(poses));
  // Self: l0's box ends at x = 0.2 of its frame; l4's box starts 2 cm further.
  std::vector<Eigen::Isometry3d> self = Spread();
  self[0] = At(2, 2, 2);
  self[4] = At(2.245, 2, 2);
  p = {};
  p.world_margin = 0.1;  // the world margin does not apply to self pairs
  EXPECT_FALSE(CollisionChecker(TestRobot(), TestWorld(), p).InCollision(self));
  p.self_margin = 0.03;
  EXPECT_TRUE(CollisionChecker(TestRobot(), TestWorld(), p).InCollision(self));
  p.self_margin = -0.01;
  EXPECT_THROW(CollisionChecker(TestRobot(), TestWorld(), p), InputError);
}

TEST(CollisionChecker, MovingLinksSkipOnlyStaticPairs) {
  CollisionChecker checker(TestRobot(), TestWorld());
  std::vector<Eigen::Isometry3d> poses = Spread();
  poses[0] = At(0.4, 0.0, -0.3);  // l0 in the table
  poses[1] = At(-1, -1, -1);
  EXPECT_TRUE(checker.InCollision(poses));
  const std::size_t moving[] = {2, 4};
  checker.SetMovingLinks(moving);
  EXPECT_FALSE(checker.InCollision(poses));  // l0 does not move: its collision is not re-checked
  poses[2] = At(0.4, 0.0, -0.3);             // a moving link into the table
  EXPECT_TRUE(checker.InCollision(poses));
  poses[2] = At(-1, -1, -0.9);  // a moving link against the static l1
  EXPECT_TRUE(checker.InCollision(poses));
  EXPECT_EQ(checker.FirstCollision(poses).kind, CollisionKind::kSelf);
  checker.ClearMovingLinks();
  poses[2] = Spread()[2];
  EXPECT_TRUE(checker.InCollision(poses));
}

TEST(CollisionChecker, CountsChecksAndExactTests) {
  CollisionChecker checker(TestRobot(), TestWorld());
  std::vector<Eigen::Isometry3d> poses(5);
  for (std::size_t i = 0; i < 5; ++i)
    poses[i] = At(2 + 0.5 * i, 2, 2);
  EXPECT_FALSE(checker.InCollision(poses));
  EXPECT_EQ(checker.checks(), 1u);
  EXPECT_EQ(checker.exact_tests(), 0u);  // everything far apart: decided by bounding spheres
  poses[4] = At(0.5, 0.0, 0.05);
  EXPECT_TRUE(checker.InCollision(poses));
  EXPECT_EQ(checker.checks(), 2u);
  EXPECT_GE(checker.exact_tests(), 1u);
  checker.ResetCounters();
  EXPECT_EQ(checker.checks(), 0u);
  EXPECT_EQ(checker.exact_tests(), 0u);
}

TEST(CollisionChecker, MovedBodyIsCheckedAtItsNewPose) {
  CollisionChecker checker(TestRobot(), TestWorld());
  std::vector<Eigen::Isometry3d> poses(5);
  for (std::size_t i = 0; i < 5; ++i)
    poses[i] = At(2 + 0.5 * i, 2, 2);
  EXPECT_FALSE(checker.InCollision(poses));
  checker.SetBodyPose(*checker.world().Find("ball"), At(2.5, 2, 2.1));
  EXPECT_TRUE(checker.InCollision(poses));
}

TEST(CollisionChecker, RejectsShapesAndPairsOutsideTheRobot) {
  RobotCollisionModel m = TestRobot();
  m.shapes.push_back({5, {Shape::Sphere(0.1), At(0, 0, 0)}});
  EXPECT_THROW(CollisionChecker(m, TestWorld()), InputError);
  m = TestRobot();
  m.ignored_pairs = {{0, 9}};
  EXPECT_THROW(CollisionChecker(m, TestWorld()), InputError);
  CollisionWorld w;
  w.AddObstacle("a", {});
  EXPECT_THROW(w.AddObject("a", {}), InputError);
}

}  // namespace
}  // namespace ambidex::collision
