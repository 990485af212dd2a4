// Batched edge checking (SegmentValidator, CollisionChecker::FirstCollidingState) gives exactly the
// answers of checking every state one by one: on a small synthetic arm for every block setting,
// and on ARMAR-III in the kitchen (both arms, with and without the hip, restricted to the moving
// links or not) on random states and edges.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framework/common/error.hpp"
#include "framework/robotics/collision/collision_checker.hpp"
#include "framework/robotics/collision/discrete_motion_validator.hpp"
#include "framework/robotics/collision/robot_state_validator.hpp"
#include "tests/unit/collision/small_arm.hpp"

#include "framework/robotics/collision/kinematic_tree_adapter.hpp"
#include "framework/robotics/scene/scene_loader.hpp"
#include "tests/unit/collision/armar3_robot.hpp"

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

/// The small arm's configuration-independent motion bounds (small_arm.hpp).
std::vector<double> SmallArmMotionBound() {
  return testing::SmallArmMotionBound(false).per_unit;
}

TEST(SegmentValidator, SmallArmClearanceEdgesMatchStateByStateAndSkipStates) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-3.2, 3.2);
  int blocked = 0, free = 0;
  std::size_t states = 0, steps = 0;
  // The configuration-independent bounds, and the configuration-dependent ones (axes).
  const struct {
    std::size_t block;
    bool axes;
  } settings[] = {{1, false}, {5, false}, {12, false}, {64, false}, {1, true}, {12, true}};
  for (const auto [block, axes] : settings) {
    RobotStateValidatorParams p;
    p.segment_block = block;
    p.motion_bound = testing::SmallArmMotionBound(axes);
    RobotStateValidator clearance = MakeSmallArm(p);
    RobotStateValidator plain = MakeSmallArm({});
    DiscreteMotionValidator edges(clearance, {0.02});
    DiscreteMotionValidator one_by_one(plain, {0.02, StepMetric::kMaxAbs, false, 0, false});
    for (int e = 0; e < 300; ++e) {
      const double a[] = {u(rng), u(rng), u(rng)};
      if (!plain.IsValid(a)) continue;
      // Long edges half the time, short ones (a few states, near obstacles) the rest.
      const double scale = e % 2 ? 1.0 : 0.05;
      const double b[] = {a[0] + scale * u(rng), a[1] + scale * u(rng), a[2] + scale * u(rng)};
      const bool expected = one_by_one.IsValid(a, b);
      ASSERT_EQ(edges.IsValid(a, b), expected)
          << "block " << block << " axes " << axes << " edge " << e;
      ASSERT_LE(edges.last_states_checked(), edges.Steps(a, b) + 1);
      if (expected) {
        ++free;
        states += edges.last_states_checked();
        steps += edges.Steps(a, b);
      } else {
        ++blocked;
      }
    }
  }
  EXPECT_GT(free, 100);
  EXPECT_GT(blocked, 100);
  EXPECT_LT(states, steps / 2) << "clearance should prove most states of free edges";
}

TEST(CollisionChecker, FreeTimeAnswersInCollisionAndProvesTheNeighbourhoodFree) {
  RobotStateValidator v = MakeSmallArm({});
  CollisionChecker checker = v.checker();
  const std::vector<double> bound = SmallArmMotionBound();
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-2.4, 2.4), unit(-1.0, 1.0), frac(0.0, 1.0);
  int proven = 0, zero = 0, colliding = 0;
  std::vector<double> speed(3);
  for (int trial = 0; trial < 2000; ++trial) {
    const double a[] = {u(rng), u(rng), u(rng)};
    const double d[] = {unit(rng), unit(rng), unit(rng)};
    for (int l = 0; l < 3; ++l) {
      speed[static_cast<std::size_t>(l)] = 0.0;
      for (int j = 0; j <= l; ++j)
        speed[static_cast<std::size_t>(l)] +=
            std::abs(d[j]) * bound[static_cast<std::size_t>(j * 3 + l)];
    }
    v.IsValid(a);
    const std::vector<Eigen::Isometry3d> poses(v.link_poses().begin(), v.link_poses().end());
    const double tau = checker.FreeTime(poses, speed, 1.0);
    ASSERT_LE(tau, 1.0);
    ASSERT_EQ(tau < 0.0, checker.InCollision(poses)) << "trial " << trial;
    colliding += tau < 0.0;
    if (tau <= 0.0) {
      zero += tau == 0.0;
      continue;
    }
    ++proven;
    for (int k = 0; k < 5; ++k) {  // states within tau along +-d are free
      const double s = tau * (2.0 * frac(rng) - 1.0);
      const double q[] = {a[0] + s * d[0], a[1] + s * d[1], a[2] + s * d[2]};
      v.IsValid(q);
      ASSERT_FALSE(checker.InCollision(v.link_poses())) << "trial " << trial << " s " << s;
    }
  }
  EXPECT_GT(proven, 500);
  EXPECT_GT(zero, 5);
  EXPECT_GT(colliding, 100);
}

TEST(CollisionChecker, FreeTimeOnALatticeIsTheRoundedDownClearanceInAnyPairOrder) {
  RobotStateValidator v = MakeSmallArm({});
  // Two copies that see the states in different orders (FreeTime evaluates the pair that
  // limited its previous call first), one of them rounding tau down to a lattice.
  CollisionChecker plain = v.checker();
  CollisionChecker lattice = v.checker();
  const std::vector<double> bound = SmallArmMotionBound();
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-2.4, 2.4), unit(-1.0, 1.0);
  std::vector<double> speed(3);
  std::vector<std::vector<Eigen::Isometry3d>> states;
  std::vector<std::vector<double>> speeds;
  for (int trial = 0; trial < 1000; ++trial) {
    const double a[] = {u(rng), u(rng), u(rng)};
    const double d[] = {unit(rng), unit(rng), unit(rng)};
    for (int l = 0; l < 3; ++l) {
      speed[static_cast<std::size_t>(l)] = 0.0;
      for (int j = 0; j <= l; ++j)
        speed[static_cast<std::size_t>(l)] +=
            std::abs(d[j]) * bound[static_cast<std::size_t>(j * 3 + l)];
    }
    v.IsValid(a);
    states.emplace_back(v.link_poses().begin(), v.link_poses().end());
    speeds.push_back(speed);
  }
  const double step = 1.0 / 50.0;
  int positive = 0, rounded_to_zero = 0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const std::size_t r = states.size() - 1 - i;  // the lattice copy goes backwards
    const double tau = plain.FreeTime(states[i], speeds[i], 1.0);
    const double tau_r = plain.FreeTime(states[r], speeds[r], 1.0);
    const double lat = lattice.FreeTime(states[r], speeds[r], 1.0, step);
    ASSERT_EQ(lat < 0.0, tau_r < 0.0) << "state " << r;
    ASSERT_EQ(tau < 0.0, plain.InCollision(states[i])) << "state " << i;
    if (tau_r < 0.0) continue;
    const double k = std::round(lat / step);
    ASSERT_NEAR(lat, k * step, 1e-12) << "state " << r << ": not a whole number of steps";
    ASSERT_LE(lat, tau_r + 1e-12) << "state " << r;
    ASSERT_GT(lat + step, tau_r - 1e-12) << "state " << r << ": rounded down by more than a step";
    positive += lat > 0.0;
    rounded_to_zero += lat == 0.0 && tau_r > 0.0;
  }
  EXPECT_GT(positive, 300);
  EXPECT_GT(rounded_to_zero, 5);
}

TEST(SegmentValidator, RejectsAMotionBoundOfTheWrongSize) {
  RobotStateValidatorParams p;
  p.motion_bound.per_unit = {1.0, 2.0};
  EXPECT_THROW(MakeSmallArm(p), InputError);
  p.motion_bound.per_unit.assign(9, 1.0);
  p.motion_bound.per_unit[4] = -1.0;
  EXPECT_THROW(MakeSmallArm(p), InputError);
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

struct Kitchen {
  const model::KinematicTree& tree = testing::GetArmar3().tree;
  const model::EndEffectorSet& eefs = testing::GetArmar3().eefs;
  scene::Scene scene = scene::LoadScene(testing::kSourceRoot + "/scenes/kitchen.yaml");
};

const Kitchen& GetKitchen() {
  static const Kitchen k;
  return k;
}

/// The planner's validator for one end effector (the hand's contact shapes may touch the target,
/// the palm may not, as GraspPlanningProblem sets it up); `clearance` adds
/// the chain's motion bounds (clearance-based edges, as GraspPlanningProblem sets up).
RobotStateValidator MakeArmValidator(const model::Chain& chain, const std::string& eef,
                                     bool restricted, bool clearance = false) {
  const Kitchen& k = GetKitchen();
  CollisionChecker checker(MakeRobotCollisionModel(k.tree, &k.eefs),
                           CollisionWorld::FromScene(k.scene));
  AllowHandTouch(checker, k.tree, k.eefs, eef, *checker.world().Find(k.scene.target().name));
  if (restricted) checker.SetMovingLinks(MovingLinks(k.tree, chain));
  RobotStateValidatorParams limits;
  limits.lower.assign(chain.lower_limits().begin(), chain.lower_limits().end());
  limits.upper.assign(chain.upper_limits().begin(), chain.upper_limits().end());
  if (clearance) limits.motion_bound = ChainMotionBounds(k.tree, chain);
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

/// Free / blocked counts of random edges, and the states checked against the lattice steps of
/// the free ones.
struct EdgeTally {
  int free = 0;
  int blocked = 0;
  std::size_t states = 0;
  std::size_t steps = 0;
};

/// Draws edge `index` of a comparison into a and b (within the chain's limits).
using EdgeSampler = std::function<void(int index, std::mt19937& rng, const model::Chain& chain,
                                       std::vector<double>& a, std::vector<double>& b)>;

/// Checks `count` random edges from valid starts with the clearance validator and with every
/// state at 0.01 rad one by one: the answers must be equal, and no edge checks more states than
/// its lattice has.
void CompareClearanceEdges(const model::Chain& chain, const std::string& eef, bool restricted,
                           std::uint32_t seed, int count, const EdgeSampler& sample,
                           const std::string& label, EdgeTally& tally) {
  RobotStateValidator clearance = MakeArmValidator(chain, eef, restricted, true);
  RobotStateValidator plain = MakeArmValidator(chain, eef, restricted);
  DiscreteMotionValidator edges(clearance, {0.01});
  DiscreteMotionValidator one_by_one(plain, {0.01, StepMetric::kMaxAbs, false, 0, false});
  std::mt19937 rng(seed);
  const std::size_t n = static_cast<std::size_t>(chain.size());
  std::vector<double> a(n), b(n);
  const std::vector<double> zero(n, 0.0);
  plain.IsValid(zero);
  clearance.IsValid(zero);
  int edges_tried = 0;
  while (edges_tried < count) {
    sample(edges_tried, rng, chain, a, b);
    if (!plain.IsValid(a)) continue;
    ++edges_tried;
    const bool expected = one_by_one.IsValid(a, b);
    ASSERT_EQ(edges.IsValid(a, b), expected) << label << " edge " << edges_tried;
    ASSERT_LE(edges.last_states_checked(), edges.Steps(a, b) + 1);
    if (expected) {
      ++tally.free;
      tally.states += edges.last_states_checked();
      tally.steps += edges.Steps(a, b);
    } else {
      ++tally.blocked;
    }
  }
}

/// An edge from a start anywhere in the limits (`anywhere`) or near zero (arms down, free), to
/// an end within `reach` / 2 per joint of it, clamped to the limits.
void SampleEdge(std::mt19937& rng, const model::Chain& chain, bool anywhere, double reach,
                std::vector<double>& a, std::vector<double>& b) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t j = 0; j < a.size(); ++j) {
    const double lo = chain.lower_limits()[j], hi = chain.upper_limits()[j];
    a[j] = anywhere ? lo + u(rng) * (hi - lo) : std::clamp(0.3 * (u(rng) - 0.5), lo, hi);
    b[j] = std::clamp(a[j] + reach * (u(rng) - 0.5), lo, hi);
  }
}

TEST(SegmentValidator, KitchenClearanceEdgesMatchStateByStateForBothArmsWithAndWithoutHip) {
  const Kitchen& k = GetKitchen();
  // Around the start (arms down, free), anywhere, or short edges near the target.
  const EdgeSampler sample = [](int index, std::mt19937& rng, const model::Chain& chain,
                                std::vector<double>& a, std::vector<double>& b) {
    const int kind = index % 3;
    SampleEdge(rng, chain, kind == 1, kind == 2 ? 0.1 : 1.2, a, b);
  };
  EdgeTally tally;
  for (const std::string eef : {"left", "right"}) {
    for (bool hip : {false, true}) {
      for (bool restricted : {true, false}) {
        const model::Chain chain = k.eefs.MakeChain(k.tree, eef, hip);
        const std::string label =
            eef + " hip " + std::to_string(hip) + " restricted " + std::to_string(restricted);
        ASSERT_NO_FATAL_FAILURE(CompareClearanceEdges(
            chain, eef, restricted,
            static_cast<std::uint32_t>(hip * 2 + restricted + (eef == "left" ? 30 : 40)), 80,
            sample, label, tally));
      }
    }
  }
  EXPECT_GT(tally.free, 60);
  EXPECT_GT(tally.blocked, 60);
  EXPECT_LT(tally.states * 10, tally.steps * 7)
      << "clearance should prove many states of free edges";
}

/// Soundness of the clearance proofs on many random edges: never "free" where checking every
/// state at 0.01 rad finds a collision (nor the other way round), for both arms, on edges from
/// the start, anywhere, and short ones close to the target and the obstacles.
TEST(SegmentValidator, KitchenClearanceEdgesAreNeverFreeWhereTheExactCheckCollides) {
  const Kitchen& k = GetKitchen();
  // Kinds: from near the start; anywhere; from near the start again; short, anywhere.
  const EdgeSampler sample = [](int index, std::mt19937& rng, const model::Chain& chain,
                                std::vector<double>& a, std::vector<double>& b) {
    const int kind = index % 4;
    SampleEdge(rng, chain, kind == 1 || kind == 3, kind == 3 ? 0.15 : 1.0, a, b);
  };
  EdgeTally tally;
  for (const std::string eef : {"left", "right"}) {
    const model::Chain chain = k.eefs.MakeChain(k.tree, eef, false);
    ASSERT_NO_FATAL_FAILURE(
        CompareClearanceEdges(chain, eef, true, eef == "left" ? 51 : 52, 1500, sample, eef, tally));
  }
  EXPECT_GT(tally.free, 500);
  EXPECT_GT(tally.blocked, 500);
  EXPECT_LT(tally.states * 10, tally.steps * 7)
      << "clearance should prove many states of free edges";
}

/// Moving one chain joint by a small step moves no point of a link's collision shapes (their
/// corners and ends, sampled) farther than the bound times the step, in random configurations.
TEST(KinematicTreeAdapter, ChainMotionBoundsHoldInRandomConfigurations) {
  const Kitchen& k = GetKitchen();
  for (const std::string eef : {"left", "right"}) {
    for (bool hip : {false, true}) {
      const model::Chain chain = k.eefs.MakeChain(k.tree, eef, hip);
      const std::vector<double> bound = ChainMotionBounds(k.tree, chain).per_unit;
      const std::size_t nl = static_cast<std::size_t>(k.tree.num_links());
      ASSERT_EQ(bound.size(), static_cast<std::size_t>(chain.size()) * nl);
      std::mt19937 rng(hip + (eef == "left" ? 50 : 60));
      std::uniform_real_distribution<double> u(0.0, 1.0);
      std::vector<Eigen::Isometry3d> p0(nl), p1(nl);
      Eigen::VectorXd q = Eigen::VectorXd::Zero(k.tree.num_dofs());
      int moved = 0;
      for (int trial = 0; trial < 100; ++trial) {
        for (int j = 0; j < chain.size(); ++j) {
          const int dof = chain.dofs()[static_cast<std::size_t>(j)];
          q[dof] = chain.lower_limits()[j] +
                   u(rng) * (chain.upper_limits()[j] - chain.lower_limits()[j]);
        }
        k.tree.ForwardKinematics(q, p0);
        const int j = trial % chain.size();
        const double step = 1e-3;
        Eigen::VectorXd q1 = q;
        q1[chain.dofs()[static_cast<std::size_t>(j)]] += step;
        k.tree.ForwardKinematics(q1, p1);
        for (std::size_t l = 0; l < nl; ++l) {
          for (const geometry::PlacedShape& s : k.tree.link(static_cast<int>(l)).collision) {
            const double r = s.shape.BoundingRadius();
            for (int c = 0; c < 7; ++c) {  // the shape's centre and six points on its bound
              Eigen::Vector3d local = Eigen::Vector3d::Zero();
              if (c > 0) local[(c - 1) / 2] = c % 2 ? r : -r;
              const Eigen::Vector3d x = s.pose * local;
              const double d = (p1[l] * x - p0[l] * x).norm();
              ASSERT_LE(d, bound[static_cast<std::size_t>(j) * nl + l] * step * (1 + 1e-3) + 1e-12)
                  << eef << " hip " << hip << " joint " << j << " link " << l;
              moved += d > 0.0;
            }
          }
        }
      }
      EXPECT_GT(moved, 100);
    }
  }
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

}  // namespace
}  // namespace ambidex::collision
