// The configuration-dependent motion bounds (motion_bound.hpp) are conservative: along random
// straight joint motions from random configurations, no point of any shape's bounding sphere
// moves farther (absolutely, or relative to the frame of each chain depth) than the bound, on the
// synthetic arm and on ARMAR-III (both arms, with and without the hip). They are also tighter
// than the configuration-independent bounds on average, and FreeTime with them still proves only
// free neighbourhoods.
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framework/common/error.hpp"
#include "framework/robotics/collision/collision_checker.hpp"
#include "framework/robotics/collision/motion_bound.hpp"
#include "framework/robotics/collision/robot_state_validator.hpp"
#include "tests/unit/collision/small_arm.hpp"

#include "framework/robotics/collision/kinematic_tree_adapter.hpp"
#include "tests/unit/collision/armar3_robot.hpp"

namespace ambidex::collision {
namespace {

/// A robot for the bound tests: its shapes, motion bound, limits and FK.
struct Robot {
  std::string name;
  RobotCollisionModel model;
  MotionBound bound;
  std::vector<double> lower, upper;
  std::function<void(std::span<const double>, std::span<Eigen::Isometry3d>)> fk;
};

Robot SmallArm() {
  return {"small arm",        testing::SmallArmModel(), testing::SmallArmMotionBound(true),
          {-3.0, -2.5, -2.5}, {3.0, 2.5, 2.5},          testing::SmallArmForwardKinematics};
}

using testing::Armar3;
using testing::GetArmar3;

Robot Armar3Chain(const std::string& eef, bool hip) {
  const Armar3& a = GetArmar3();
  const auto chain = std::make_shared<const model::Chain>(a.eefs.MakeChain(a.tree, eef, hip));
  Robot r;
  r.name = eef + (hip ? " with hip" : "");
  r.model = MakeRobotCollisionModel(a.tree, &a.eefs);
  r.bound = ChainMotionBounds(a.tree, *chain);
  r.lower.assign(chain->lower_limits().begin(), chain->lower_limits().end());
  r.upper.assign(chain->upper_limits().begin(), chain->upper_limits().end());
  r.fk = [chain, &a](std::span<const double> q, std::span<Eigen::Isometry3d> poses) {
    Eigen::VectorXd full = Eigen::VectorXd::Zero(a.tree.num_dofs());
    chain->Scatter(Eigen::Map<const Eigen::VectorXd>(q.data(), chain->size()), full);
    a.tree.ForwardKinematics(full, poses);
  };
  return r;
}

std::vector<Robot> Robots() {
  std::vector<Robot> robots;
  robots.push_back(SmallArm());
  for (const std::string eef : {"left", "right"}) {
    for (bool hip : {false, true})
      robots.push_back(Armar3Chain(eef, hip));
  }
  return robots;
}

/// Points of a shape's bounding sphere in the link frame: the centre, the six ends of the axes
/// and the eight corner directions.
std::vector<Eigen::Vector3d> SpherePoints(const geometry::PlacedShape& s) {
  const double r = s.shape.BoundingRadius();
  std::vector<Eigen::Vector3d> points{Eigen::Vector3d::Zero()};
  for (int a = 0; a < 3; ++a) {
    for (double sign : {-1.0, 1.0}) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      p[a] = sign * r;
      points.push_back(p);
    }
  }
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d d(c & 1 ? 1.0 : -1.0, c & 2 ? 1.0 : -1.0, c & 4 ? 1.0 : -1.0);
    points.push_back(d.normalized() * r);
  }
  for (Eigen::Vector3d& p : points)
    p = s.pose * p;
  return points;
}

/// A random configuration within the limits and a random direction of max-norm `reach`.
void RandomMotion(const Robot& robot, std::mt19937& rng, double reach, std::vector<double>& q,
                  std::vector<double>& delta) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double m = 0.0;
  for (std::size_t j = 0; j < q.size(); ++j) {
    q[j] = robot.lower[j] + u(rng) * (robot.upper[j] - robot.lower[j]);
    delta[j] = u(rng) < 0.15 ? 0.0 : 2.0 * u(rng) - 1.0;  // some joints do not move
    m = std::max(m, std::abs(delta[j]));
  }
  for (double& d : delta)
    d = m > 0.0 ? reach * d / m : 0.0;
}

TEST(LinkMotionBounds, NoShapePointMovesFartherThanTheBoundAbsolutelyOrRelativeToAnyDepth) {
  for (const Robot& robot : Robots()) {
    const std::size_t dof = robot.lower.size(), nl = robot.model.num_links;
    LinkMotionBounds bounds(robot.bound, robot.model, dof);
    ASSERT_EQ(bounds.stride(), dof + 1);
    std::mt19937 rng(static_cast<std::uint32_t>(dof * 7 + robot.name.size()));
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> q(dof), delta(dof), qs(dof);
    std::vector<Eigen::Isometry3d> p0(nl), p1(nl);
    double worst = 0.0;  // largest displacement / bound seen (the bound is not vacuous)
    int tested = 0;
    for (int trial = 0; trial < 150; ++trial) {
      RandomMotion(robot, rng, trial % 3 == 0 ? 1.5 : 0.5, q, delta);
      robot.fk(q, p0);
      bounds.SetDirection(delta);
      bounds.SetConfiguration(p0);
      const double tau = trial % 2 ? u(rng) : 0.1 * u(rng);
      for (int k = 0; k < 6; ++k) {
        const double s = k == 0 ? tau : k == 1 ? -tau : tau * (2.0 * u(rng) - 1.0);
        for (std::size_t j = 0; j < dof; ++j)
          qs[j] = q[j] + s * delta[j];
        robot.fk(qs, p1);
        for (const LinkShape& shape : robot.model.shapes) {
          const std::size_t l = shape.link;
          const std::size_t depth = robot.bound.depth[l];
          const std::vector<Eigen::Vector3d> points = SpherePoints(shape.shape);
          for (std::size_t m = 0; m <= depth; ++m) {
            // The frame joints 0..m-1 move rigidly: the world, or the link of axis m - 1.
            const Eigen::Isometry3d f0 =
                m == 0 ? Eigen::Isometry3d::Identity() : p0[robot.bound.axes[m - 1].link];
            const Eigen::Isometry3d f1 =
                m == 0 ? Eigen::Isometry3d::Identity() : p1[robot.bound.axes[m - 1].link];
            const double bound = bounds.Displacement(l, m, std::abs(s));
            for (const Eigen::Vector3d& x : points) {
              const double d = (f1.inverse() * (p1[l] * x) - f0.inverse() * (p0[l] * x)).norm();
              ASSERT_LE(d, bound * (1.0 + 1e-9) + 1e-12) << robot.name << " link " << l << " depth "
                                                         << m << " trial " << trial << " s " << s;
              if (bound > 1e-6) worst = std::max(worst, d / bound);
              ++tested;
            }
          }
        }
      }
    }
    EXPECT_GT(tested, 1000) << robot.name;
    EXPECT_GT(worst, 0.5) << robot.name << ": the bound should be close to the motion somewhere";
  }
}

TEST(LinkMotionBounds, TighterThanTheConfigurationIndependentBoundsOnAverage) {
  for (const Robot& robot : Robots()) {
    const std::size_t dof = robot.lower.size();
    LinkMotionBounds bounds(robot.bound, robot.model, dof);
    std::mt19937 rng(static_cast<std::uint32_t>(3 + dof));
    std::vector<double> q(dof), delta(dof);
    std::vector<Eigen::Isometry3d> poses(robot.model.num_links);
    // Edges of 0.5 rad, radii of one to fifteen of their 0.01 rad steps: what an edge check
    // proves around a state.
    double dependent = 0.0, independent = 0.0;
    int tighter = 0, cases = 0;
    for (int trial = 0; trial < 300; ++trial) {
      RandomMotion(robot, rng, 0.5, q, delta);
      robot.fk(q, poses);
      bounds.SetDirection(delta);
      bounds.SetConfiguration(poses);
      const double tau = 0.02 * (1 + trial % 15);
      for (const LinkShape& shape : robot.model.shapes) {
        if (robot.bound.depth[shape.link] == 0) continue;
        const double a = bounds.Displacement(shape.link, 0, tau);
        const double b = bounds.IndependentDisplacement(shape.link, 0, tau);
        dependent += a;
        independent += b;
        tighter += a < b;
        ++cases;
      }
    }
    ASSERT_GT(cases, 0);
    EXPECT_LT(dependent, 0.8 * independent) << robot.name;
    EXPECT_GT(tighter, cases / 2) << robot.name;
  }
}

// With the hip, the arm and the torso both move: their relative motion (through the arm's joints
// only) is much smaller than the sum of both links' motions, which the self pairs used before.
TEST(LinkMotionBounds, SelfPairsOfOneChainMoveLessRelativeToEachOtherThanTheSumOfTheirMotions) {
  const Robot robot = Armar3Chain("left", true);
  const std::size_t dof = robot.lower.size();
  const RobotCollisionModel& model = robot.model;
  CollisionChecker checker(model, CollisionWorld{});
  LinkMotionBounds bounds(robot.bound, model, dof);
  std::mt19937 rng(9);
  std::vector<double> q(dof), delta(dof);
  std::vector<Eigen::Isometry3d> poses(model.num_links);
  double relative = 0.0, summed = 0.0;
  int pairs = 0;
  for (int trial = 0; trial < 200; ++trial) {
    RandomMotion(robot, rng, 0.5, q, delta);
    robot.fk(q, poses);
    bounds.SetDirection(delta);
    bounds.SetConfiguration(poses);
    for (const auto& [a, b] : checker.self_pairs()) {
      const std::size_t m = std::min(robot.bound.depth[a], robot.bound.depth[b]);
      if (m == 0) continue;  // a link the chain does not move: no relative part
      relative += bounds.Displacement(a, m, 0.1) + bounds.Displacement(b, m, 0.1);
      summed += bounds.Displacement(a, 0, 0.1) + bounds.Displacement(b, 0, 0.1);
      ++pairs;
    }
  }
  ASSERT_GT(pairs, 100);
  EXPECT_LT(relative, 0.7 * summed);
}

// The validator's variant keeps only the depths its self pairs need: those equal the full
// evaluation exactly, the others give no proof (infinite).
TEST(LinkMotionBounds, TheSelfPairVariantKeepsTheNeededDepthsExactly) {
  const Robot robot = Armar3Chain("right", true);
  const std::size_t dof = robot.lower.size();
  CollisionChecker checker(robot.model, CollisionWorld{});
  LinkMotionBounds all(robot.bound, robot.model, dof);
  LinkMotionBounds some(robot.bound, robot.model, dof, checker.self_pairs());
  std::mt19937 rng(13);
  std::vector<double> q(dof), delta(dof);
  std::vector<Eigen::Isometry3d> poses(robot.model.num_links);
  int infinite = 0, pairs = 0;
  for (int trial = 0; trial < 50; ++trial) {
    RandomMotion(robot, rng, 0.5, q, delta);
    robot.fk(q, poses);
    for (LinkMotionBounds* b : {&all, &some}) {
      b->SetDirection(delta);
      b->SetConfiguration(poses);
    }
    for (const LinkShape& shape : robot.model.shapes) {
      const std::size_t l = shape.link;
      ASSERT_EQ(some.Displacement(l, 0, 0.1), all.Displacement(l, 0, 0.1)) << "link " << l;
      for (std::size_t m = 1; m < robot.bound.depth[l]; ++m)
        infinite += std::isinf(some.Displacement(l, m, 0.1));
    }
    for (const auto& [a, b] : checker.self_pairs()) {
      const std::size_t m = std::min(robot.bound.depth[a], robot.bound.depth[b]);
      ASSERT_EQ(some.Displacement(a, m, 0.1), all.Displacement(a, m, 0.1)) << a << " " << b;
      ASSERT_EQ(some.Displacement(b, m, 0.1), all.Displacement(b, m, 0.1)) << a << " " << b;
      pairs += m > 0;
    }
  }
  EXPECT_GT(pairs, 0);
  EXPECT_GT(infinite, 0);
}

// FreeTime with the configuration-dependent bounds (quadratic and relative terms) answers
// InCollision and proves only free neighbourhoods along the motion.
TEST(LinkMotionBounds, FreeTimeWithThemProvesOnlyFreeNeighbourhoods) {
  RobotStateValidator v = testing::MakeSmallArm({});
  CollisionChecker checker = v.checker();
  const Robot robot = SmallArm();
  LinkMotionBounds bounds(robot.bound, robot.model, 3);
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> frac(0.0, 1.0);
  std::vector<double> a(3), d(3), q(3);
  int proven = 0, colliding = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    RandomMotion(robot, rng, 1.0, a, d);
    if (!v.IsValid(a)) {
      ++colliding;
      const std::vector<Eigen::Isometry3d> poses(v.link_poses().begin(), v.link_poses().end());
      bounds.SetDirection(d);
      bounds.SetConfiguration(poses);
      ASSERT_LT(checker.FreeTime(poses, bounds.motion(), 1.0), 0.0) << "trial " << trial;
      continue;
    }
    const std::vector<Eigen::Isometry3d> poses(v.link_poses().begin(), v.link_poses().end());
    bounds.SetDirection(d);
    bounds.SetConfiguration(poses);
    const double tau = checker.FreeTime(poses, bounds.motion(), 1.0, trial % 2 ? 0.02 : 0.0);
    ASSERT_GE(tau, 0.0) << "trial " << trial;
    if (tau == 0.0) continue;
    ++proven;
    for (int k = 0; k < 8; ++k) {
      const double s = k == 0 ? tau : k == 1 ? -tau : tau * (2.0 * frac(rng) - 1.0);
      for (std::size_t j = 0; j < 3; ++j)
        q[j] = a[j] + s * d[j];
      std::vector<Eigen::Isometry3d> at(3);
      testing::SmallArmForwardKinematics(q, at);
      ASSERT_FALSE(checker.InCollision(at)) << "trial " << trial << " s " << s;
    }
  }
  EXPECT_GT(proven, 500);
  EXPECT_GT(colliding, 100);
}

TEST(LinkMotionBounds, RejectsInconsistentBounds) {
  const RobotCollisionModel model = testing::SmallArmModel();
  EXPECT_NO_THROW(LinkMotionBounds(testing::SmallArmMotionBound(true), model, 3));
  MotionBound b = testing::SmallArmMotionBound(true);
  b.axes.pop_back();
  EXPECT_THROW(LinkMotionBounds(b, model, 3), InputError);
  b = testing::SmallArmMotionBound(true);
  b.axes[1].direction = Eigen::Vector3d(0, 0, 2);
  EXPECT_THROW(LinkMotionBounds(b, model, 3), InputError);
  b = testing::SmallArmMotionBound(true);
  b.axes[2].link = 3;
  EXPECT_THROW(LinkMotionBounds(b, model, 3), InputError);
  b = testing::SmallArmMotionBound(true);
  b.depth[1] = 1;  // but joint 1 moves link 1 (per_unit[1 * 3 + 1] > 0)
  EXPECT_THROW(LinkMotionBounds(b, model, 3), InputError);
  b = testing::SmallArmMotionBound(true);
  b.depth[2] = 4;
  EXPECT_THROW(LinkMotionBounds(b, model, 3), InputError);
  b = testing::SmallArmMotionBound(true);
  b.depth.pop_back();
  EXPECT_THROW(LinkMotionBounds(b, model, 3), InputError);
  // Through the validator's settings too.
  RobotStateValidatorParams p;
  p.motion_bound = testing::SmallArmMotionBound(true);
  p.motion_bound.axes[0].direction = Eigen::Vector3d::Zero();
  EXPECT_THROW(testing::MakeSmallArm(p), InputError);
}

}  // namespace
}  // namespace ambidex::collision
