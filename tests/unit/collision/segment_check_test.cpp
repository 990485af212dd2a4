// Batched edge checking (SegmentValidator, CollisionChecker::FirstCollidingState) gives exactly the
// answers of checking every state one by one: on a small synthetic arm for every block setting,
// and on ARMAR-III in the kitchen (both arms, with and without the hip, restricted to the moving
// links or not) on random states and edges.
#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framework/collision/collision_checker.hpp"
#include "framework/collision/discrete_motion_validator.hpp"
#include "framework/collision/robot_state_validator.hpp"
#include "framework/common/error.hpp"
#include "tests/unit/collision/small_arm.hpp"

#ifdef AMBIDEX_HAVE_MODEL
#include "framework/collision/kinematic_tree_adapter.hpp"
#include "framework/scene/scene_loader.hpp"
#endif

namespace ambidex::collision {
namespace {

using geometry::Shape;

using testing::At;
using testing::MakeSmallArm;

TEST(SegmentValidator, SmallArmEdgesMatchStateByStateForEveryBlockSetting) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3.2, 3.2);  // some states leave the limits
  int blocked = 0, free = 0;
  for (std::size_t coarse : {0u, 1u, 4u, 8u}) {
    for (std::size_t block : {1u, 2u, 5u, 12u, 64u}) {
      RobotStateValidatorParams p;
      p.segment_coarse = coarse;
      p.segment_block = block;
      RobotStateValidator batched = MakeSmallArm(p);
      RobotStateValidator plain = MakeSmallArm(p);
      DiscreteMotionValidator edges(batched, {0.02});
      DiscreteMotionValidator one_by_one(plain, {0.02, StepMetric::kMaxAbs, false, 0, false});
      ASSERT_TRUE(edges.segment_aware());
      ASSERT_FALSE(one_by_one.segment_aware());
      for (int e = 0; e < 150; ++e) {
        const double a[] = {u(rng), u(rng), u(rng)};
        if (!plain.IsValid(a)) continue;
        const double b[] = {u(rng), u(rng), u(rng)};
        const bool expected = one_by_one.IsValid(a, b);
        ASSERT_EQ(edges.IsValid(a, b), expected)
            << "coarse " << coarse << " block " << block << " edge " << e;
        ASSERT_LE(edges.last_states_checked(), edges.Steps(a, b));
        if (expected) {
          EXPECT_EQ(edges.last_states_checked(), edges.Steps(a, b));
          ++free;
        } else {
          EXPECT_GE(edges.last_states_checked(), 1u);
          ++blocked;
        }
      }
    }
  }
  EXPECT_GT(free, 100);
  EXPECT_GT(blocked, 100);
}

TEST(SegmentValidator, BlockedEndStateFailsAfterOneCheckAndCountsStates) {
  RobotStateValidator v = MakeSmallArm({});
  DiscreteMotionValidator edges(v, {0.01});
  const double a[] = {0.0, 0.0, 0.0};
  const double b[] = {0.6, 0.0, 0.0};  // the hand ends inside the box
  ASSERT_TRUE(v.IsValid(a));
  ASSERT_FALSE(v.IsValid(b));
  v.ResetCounters();
  EXPECT_FALSE(edges.IsValid(a, b));
  EXPECT_EQ(edges.last_states_checked(), 1u);
  EXPECT_EQ(v.state_checks(), 1u);
  const double c[] = {0.3, 0.0, 0.0};  // free: every state at 0.01 rad
  v.ResetCounters();
  std::size_t checked = 0;
  ASSERT_TRUE(v.SegmentValid(a, c, 30, checked));
  EXPECT_EQ(checked, 30u);
  EXPECT_EQ(v.state_checks(), 30u);
}

TEST(SegmentValidator, RejectsBadBlockSettings) {
  RobotStateValidatorParams p;
  p.segment_block = 0;
  EXPECT_THROW(MakeSmallArm(p), InputError);
  p.segment_block = 65;
  EXPECT_THROW(MakeSmallArm(p), InputError);
  p.segment_block = 4;
  p.segment_coarse = 9;
  EXPECT_THROW(MakeSmallArm(p), InputError);
}

TEST(CollisionChecker, FirstCollidingStateIsTheFirstStateInCollision) {
  RobotStateValidator v = MakeSmallArm({});
  CollisionChecker& batched = v.checker();
  CollisionChecker single = batched;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<Eigen::Isometry3d> poses;
  int hits = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const std::size_t count = 1 + trial % 20;
    poses.assign(count * 3, Eigen::Isometry3d::Identity());
    const double a[] = {u(rng), u(rng), u(rng)};
    const double d[] = {0.2 * u(rng), 0.2 * u(rng), 0.2 * u(rng)};
    std::size_t expected = count;
    for (std::size_t s = 0; s < count; ++s) {
      const double t = static_cast<double>(s) / static_cast<double>(count);
      const double q[] = {a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]};
      v.IsValid(q);  // fills the validator's link poses (limits are wider than u's range)
      std::copy(v.link_poses().begin(), v.link_poses().end(), poses.begin() + s * 3);
      if (expected == count && single.InCollision(v.link_poses())) expected = s;
    }
    ASSERT_EQ(batched.FirstCollidingState(poses, count), expected) << "trial " << trial;
    hits += expected < count;
  }
  EXPECT_GT(hits, 50);
  EXPECT_LT(hits, 280);
}

#ifdef AMBIDEX_HAVE_MODEL

const std::string kRoot = AMBIDEX_SOURCE_DIR;

struct Kitchen {
  model::KinematicTree tree =
      model::KinematicTree::FromUrdfFile(kRoot + "/robots/armar3/armar3.urdf");
  model::EndEffectorSet eefs =
      model::EndEffectorSet::Load(kRoot + "/robots/armar3/armar3.eef.yaml", tree);
  scene::Scene scene = scene::LoadScene(kRoot + "/scenes/kitchen.yaml");
};

const Kitchen& GetKitchen() {
  static const Kitchen k;
  return k;
}

/// The planner's validator for one end effector (hand may touch the target).
RobotStateValidator MakeArmValidator(const model::Chain& chain, const std::string& eef,
                                     bool restricted) {
  const Kitchen& k = GetKitchen();
  CollisionChecker checker(MakeRobotCollisionModel(k.tree, &k.eefs),
                           CollisionWorld::FromScene(k.scene));
  checker.AllowTouch(HandLinkIndices(k.tree, k.eefs, eef),
                     *checker.world().Find(k.scene.target().name));
  if (restricted) checker.SetMovingLinks(MovingLinks(k.tree, chain));
  RobotStateValidatorParams limits;
  limits.lower.assign(chain.lower_limits().begin(), chain.lower_limits().end());
  limits.upper.assign(chain.upper_limits().begin(), chain.upper_limits().end());
  return RobotStateValidator(
      chain.size(),
      MakeChainForwardKinematics(k.tree, chain, Eigen::VectorXd::Zero(k.tree.num_dofs())),
      std::move(checker), limits);
}

TEST(SegmentValidator, KitchenEdgesMatchStateByStateForBothArmsWithAndWithoutHip) {
  const Kitchen& k = GetKitchen();
  int free = 0, blocked = 0;
  for (const std::string eef : {"left", "right"}) {
    for (bool hip : {false, true}) {
      for (bool restricted : {true, false}) {
        const model::Chain chain = k.eefs.MakeChain(k.tree, eef, hip);
        RobotStateValidator batched = MakeArmValidator(chain, eef, restricted);
        RobotStateValidator plain = MakeArmValidator(chain, eef, restricted);
        DiscreteMotionValidator edges(batched, {0.01});
        DiscreteMotionValidator one_by_one(plain, {0.01, StepMetric::kMaxAbs, false, 0, false});
        ASSERT_TRUE(edges.segment_aware());
        std::mt19937 rng(hip * 2 + restricted + (eef == "left" ? 10 : 20));
        std::uniform_real_distribution<double> u(0.0, 1.0);
        const std::size_t n = static_cast<std::size_t>(chain.size());
        std::vector<double> a(n), b(n);
        const std::vector<double> zero(n, 0.0);
        plain.IsValid(zero);
        batched.IsValid(zero);
        int edges_tried = 0;
        while (edges_tried < 60) {
          for (std::size_t j = 0; j < n; ++j) {
            const double lo = chain.lower_limits()[j], hi = chain.upper_limits()[j];
            // Around the start (arms down, free) half the time, anywhere the rest.
            a[j] = edges_tried % 2 ? lo + u(rng) * (hi - lo)
                                   : std::clamp(0.3 * (u(rng) - 0.5), lo, hi);
            b[j] = std::clamp(a[j] + 1.2 * (u(rng) - 0.5), lo, hi);
          }
          if (!plain.IsValid(a)) continue;
          ++edges_tried;
          const bool expected = one_by_one.IsValid(a, b);
          ASSERT_EQ(edges.IsValid(a, b), expected)
              << eef << " hip " << hip << " restricted " << restricted << " edge " << edges_tried;
          if (expected) {
            EXPECT_EQ(edges.last_states_checked(), edges.Steps(a, b));
            ++free;
          } else {
            ++blocked;
          }
        }
      }
    }
  }
  EXPECT_GT(free, 60);
  EXPECT_GT(blocked, 60);
}

TEST(CollisionChecker, KitchenFirstCollidingStateMatchesInCollision) {
  const Kitchen& k = GetKitchen();
  const model::Chain chain = k.eefs.MakeChain(k.tree, "right", false);
  RobotStateValidator v = MakeArmValidator(chain, "right", true);
  const std::size_t n = static_cast<std::size_t>(chain.size());
  const std::vector<double> zero(n, 0.0);
  ASSERT_TRUE(v.IsValid(zero));
  CollisionChecker batched = v.checker();
  CollisionChecker single = v.checker();
  const std::size_t nl = static_cast<std::size_t>(k.tree.num_links());
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> a(n), q(n);
  std::vector<Eigen::Isometry3d> poses;
  int hits = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t count = 2 + trial % 24;
    poses.assign(count * nl, Eigen::Isometry3d::Identity());
    for (std::size_t j = 0; j < n; ++j)
      a[j] = chain.lower_limits()[j] + u(rng) * (chain.upper_limits()[j] - chain.lower_limits()[j]);
    std::size_t expected = count;
    for (std::size_t s = 0; s < count; ++s) {
      for (std::size_t j = 0; j < n; ++j)
        q[j] = std::clamp(a[j] + 0.02 * static_cast<double>(s), chain.lower_limits()[j],
                          chain.upper_limits()[j]);
      v.IsValid(q);
      std::copy(v.link_poses().begin(), v.link_poses().end(), poses.begin() + s * nl);
      if (expected == count && single.InCollision(v.link_poses())) expected = s;
    }
    ASSERT_EQ(batched.FirstCollidingState(poses, count), expected) << "trial " << trial;
    hits += expected < count;
  }
  EXPECT_GT(hits, 20);
  EXPECT_LT(hits, 190);
}

#endif  // AMBIDEX_HAVE_MODEL

}  // namespace
}  // namespace ambidex::collision
