// Batched edge checks on the sphere backend (SphereStateValidator::SegmentValid): the answer is
// exactly the state-by-state answer on many random Panda edges in every MotionBenchMaker scene
// (any state count, random and at the edge spacing; in double, 4 lanes, and in float, 8 lanes),
// including a zero-length edge, edges of
// exactly one and two steps, a blocked end state and a single blocked interior state; the lane
// kinematics match the tree's forward kinematics and are bitwise lane independent; the edge
// validators of the benchmark hand whole edges to SegmentValid.
#include <random>

#include <gtest/gtest.h>

#include "framework/robotics/sphere_collision/sphere_kinematics.hpp"
#include "framework/robotics/sphere_collision/sphere_state_validator.hpp"
#include "tests/unit/mbm/panda_fixture.hpp"
#include "tools/bench/mbm_problems.hpp"
#include "tools/bench/mbm_runner.hpp"

namespace ambidex::sphere_collision {
namespace {

class SegmentTest : public test_support::PandaProblemsTest {
 protected:
  /// Runs SphereKinematics in precision T on 200 random batches: every lane must equal the single
  /// state (bit for bit, for the state rounded to T) and the result is the largest deviation of any
  /// frame value from the kinematic tree's double FK of the unrounded state.
  template <class T>
  static double LaneKinematicsWorstError(unsigned seed) {
    constexpr int kLanes = kBatchLanes<T>;
    const model::KinematicTree& tree = *robot_->tree;
    std::vector<int> links;
    for (const LinkSpheres& l : robot_->spheres->links())
      links.push_back(l.link);
    const std::vector<int>& dofs = robot_->chain->dofs();
    const Eigen::VectorXd base = tree.NeutralConfiguration();
    SphereKinematics kin(tree, links, dofs, base);
    std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree.num_links()));
    std::vector<T> one(kin.num_frames() * kFrameValues), batch(one.size() * kLanes);
    std::mt19937 rng(seed);
    double worst = 0.0;
    for (int n = 0; n < 200; ++n) {
      std::vector<std::vector<double>> qs;
      std::vector<T> lanes(7 * kLanes);
      for (int w = 0; w < kLanes; ++w) {
        qs.push_back(RandomState(rng));
        for (int i = 0; i < 7; ++i)
          lanes[static_cast<std::size_t>(i * kLanes + w)] =
              static_cast<T>(qs.back()[static_cast<std::size_t>(i)]);
      }
      kin.Compute<kLanes>(lanes.data(), batch.data());
      for (int w = 0; w < kLanes; ++w) {
        std::vector<T> q(7);
        for (int i = 0; i < 7; ++i)
          q[static_cast<std::size_t>(i)] = lanes[static_cast<std::size_t>(i * kLanes + w)];
        kin.Compute<1>(q.data(), one.data());
        for (std::size_t v = 0; v < one.size(); ++v) {
          EXPECT_EQ(one[v], batch[v * kLanes + static_cast<std::size_t>(w)]) << "value " << v;
          if (one[v] != batch[v * kLanes + static_cast<std::size_t>(w)]) return 1e300;
        }
        Eigen::VectorXd qd = base;
        for (int i = 0; i < 7; ++i)
          qd[dofs[static_cast<std::size_t>(i)]] =
              qs[static_cast<std::size_t>(w)][static_cast<std::size_t>(i)];
        tree.ForwardKinematics(qd, poses);
        for (int l : links) {
          const std::size_t f = static_cast<std::size_t>(kin.frame_of_link(l));
          const Eigen::Isometry3d& P = poses[static_cast<std::size_t>(l)];
          for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) {
              const double e = one[f * kFrameValues + static_cast<std::size_t>(r * 3 + c)];
              worst = std::max(worst, std::abs(e - P.linear()(r, c)));
            }
            const double t = one[f * kFrameValues + 9 + static_cast<std::size_t>(r)];
            worst = std::max(worst, std::abs(t - P.translation()[r]));
          }
        }
      }
    }
    return worst;
  }
  static std::unique_ptr<SphereStateValidator> Make(const bench::MbmProblem& p,
                                                    SpherePrecision precision) {
    SphereStateValidatorParams params;
    params.precision = precision;
    return std::make_unique<SphereStateValidator>(robot_->tree, robot_->spheres, bench::WorldOf(p),
                                                  robot_->chain->dofs(), Eigen::VectorXd{}, params);
  }
  /// The reference: every state k = 1..n of the SegmentValidator contract through IsValid.
  static bool StateByState(collision::StateValidator& v, const std::vector<double>& a,
                           const std::vector<double>& b, std::size_t n) {
    std::vector<double> q(7);
    for (std::size_t k = 1; k <= n; ++k) {
      for (int i = 0; i < 7; ++i)
        q[i] = k == n ? b[i] : a[i] + (k * (1.0 / n)) * (b[i] - a[i]);
      if (!v.IsValid(q)) return false;
    }
    return true;
  }
  static void CheckBatchedEqualsStateByState(SpherePrecision precision);
};

TEST_F(SegmentTest, BatchedAnswerEqualsStateByStateOnRandomEdges) {
  for (SpherePrecision precision : {SpherePrecision::kDouble, SpherePrecision::kFloat}) {
    SCOPED_TRACE(precision == SpherePrecision::kFloat ? "float" : "double");
    CheckBatchedEqualsStateByState(precision);
  }
}

void SegmentTest::CheckBatchedEqualsStateByState(SpherePrecision precision) {
  std::mt19937 rng(41);
  int edges = 0, accepted = 0;
  for (std::size_t p = 0; p < problems_->size(); p += 14) {
    auto batched = Make((*problems_)[p], precision);
    auto single = Make((*problems_)[p], precision);
    auto edge = MakeEdgeValidator(*batched);
    ASSERT_TRUE(edge->segment_aware());
    for (int e = 0; e < 40; ++e) {
      const auto [a, b] = RandomEdge(*single, rng, 0.0, 2.5);
      // The benchmark's state count, and an unrelated one (1..70) for odd batch remainders.
      const std::size_t counts[2] = {edge->Steps(a, b),
                                     std::uniform_int_distribution<std::size_t>(1, 70)(rng)};
      for (std::size_t n : counts) {
        const bool expected = StateByState(*single, a, b, n);
        std::size_t checked = 0;
        const std::uint64_t before = batched->state_checks();
        const bool got = batched->SegmentValid(a, b, n, checked);
        ASSERT_EQ(got, expected) << "problem " << p << " edge " << e << " n " << n;
        EXPECT_EQ(batched->state_checks() - before, checked);
        EXPECT_GE(checked, 1u);
        EXPECT_LE(checked, n);
        if (got) {
          EXPECT_EQ(checked, n);
        }
        ++edges;
        accepted += got;
      }
      ASSERT_EQ(edge->IsValid(a, b), StateByState(*single, a, b, edge->Steps(a, b)));
    }
  }
  // Both answers occur often (the comparison is not vacuous).
  EXPECT_GT(accepted, edges / 5);
  EXPECT_GT(edges - accepted, edges / 20);
}

TEST_F(SegmentTest, ZeroLengthAndOneOrTwoStepEdges) {
  const bench::MbmProblem& prob = (*problems_)[120];
  auto v = robot_->MakeValidator(bench::WorldOf(prob));
  auto edge = MakeEdgeValidator(*v);
  const double spacing = kDefaultEdgeSpacing;
  std::mt19937 rng(7);
  int blocked = 0;
  for (int e = 0; e < 300; ++e) {
    std::vector<double> a = RandomState(rng);
    while (!v->IsValid(a))
      a = RandomState(rng);
    // Zero length: one state (q_b == q_a), whatever n.
    for (std::size_t n : {1u, 3u, 8u}) {
      std::size_t checked = 0;
      EXPECT_TRUE(v->SegmentValid(a, a, n, checked));
      EXPECT_EQ(checked, n);
    }
    EXPECT_EQ(edge->Steps(a, a), 1u);
    // A random direction of L2 length exactly one and two spacings.
    std::vector<double> d(7);
    double len = 0.0;
    for (int i = 0; i < 7; ++i) {
      d[i] = std::normal_distribution<double>()(rng);
      len += d[i] * d[i];
    }
    len = std::sqrt(len);
    for (int steps = 1; steps <= 2; ++steps) {
      std::vector<double> b(7);
      for (int i = 0; i < 7; ++i)
        b[i] = a[i] + d[i] / len * spacing * steps;
      ASSERT_EQ(edge->Steps(a, b), static_cast<std::size_t>(steps));
      const bool expected = StateByState(*v, a, b, static_cast<std::size_t>(steps));
      EXPECT_EQ(edge->IsValid(a, b), expected);
      blocked += !expected;
    }
  }
  EXPECT_GT(blocked, 0);
}

TEST_F(SegmentTest, BlockedEndStopsAfterOneStateAndInteriorObstacleIsFound) {
  auto empty = robot_->MakeValidator(std::make_shared<SphereWorld>());
  std::mt19937 rng(13);
  int interior = 0;
  for (int e = 0; e < 200 && interior < 20; ++e) {
    auto [a, b] = RandomEdge(*empty, rng, 0.0, 0.6);
    if (!empty->IsValid(b)) continue;  // self-collision at b
    const std::size_t n = 16;
    // A small obstacle at the hand's sphere centres of the middle state (k = 8) only.
    std::vector<double> mid(7);
    for (int i = 0; i < 7; ++i)
      mid[i] = a[i] + (8 * (1.0 / n)) * (b[i] - a[i]);
    if (!empty->IsValid(mid)) continue;
    const std::vector<Eigen::Vector3d> c = empty->world_centers();
    auto world = std::make_shared<SphereWorld>();
    world->AddSphere(c.back(), 1e-4);
    auto v = robot_->MakeValidator(world);
    if (!v->IsValid(a) || !v->IsValid(b)) continue;
    ASSERT_FALSE(v->IsValid(mid));
    ASSERT_FALSE(StateByState(*v, a, b, n));
    std::size_t checked = 0;
    EXPECT_FALSE(v->SegmentValid(a, b, n, checked));
    EXPECT_GE(checked, 2u);  // q_b, then at least the batch holding the middle state
    ++interior;
    // The same obstacle at q_b: one state checked.
    auto wb = std::make_shared<SphereWorld>();
    empty->IsValid(b);
    wb->AddSphere(empty->world_centers().back(), 1e-4);
    auto vb = robot_->MakeValidator(wb);
    checked = 0;
    EXPECT_FALSE(vb->SegmentValid(a, b, n, checked));
    EXPECT_EQ(checked, 1u);
  }
  EXPECT_GE(interior, 10);
}

TEST_F(SegmentTest, LaneKinematicsMatchTheTreeAndAreLaneIndependent) {
  EXPECT_LT(LaneKinematicsWorstError<double>(3), 1e-12);
}

TEST_F(SegmentTest, FloatLaneKinematicsMatchTheTreeAndAreLaneIndependent) {
  EXPECT_LT(LaneKinematicsWorstError<float>(4), 1e-5);
}

TEST_F(SegmentTest, ClearanceViewAndCloneAnswerAsTheValidator) {
  const bench::MbmProblem& prob = (*problems_)[333];
  auto v = robot_->MakeValidator(bench::WorldOf(prob));
  SphereClearanceValidator view(*v);
  auto clone = view.Clone();
  std::mt19937 rng(23);
  int valid = 0;
  for (int n = 0; n < 500; ++n) {
    const std::vector<double> q = RandomState(rng);
    const bool ok = v->IsValid(q);
    EXPECT_EQ(view.IsValid(q), ok);
    EXPECT_EQ(clone->IsValid(q), ok);
    EXPECT_EQ(view.FreeRadius(q, q, 0.5) >= 0.0, ok);
    valid += ok;
  }
  EXPECT_EQ(view.state_checks(), v->state_checks());
  EXPECT_GT(valid, 0);
  EXPECT_LT(valid, 500);
}

}  // namespace
}  // namespace ambidex::sphere_collision
