// Clearance-aware checking on the sphere backend: FreeRadius agrees with IsValid and its proven
// radius is really free; the clearance-aware edge validator gives the plain fine check's answer
// on many random Panda edges in every MotionBenchMaker scene (never accepts a colliding edge) with
// about as many state checks; refine_levels checks the bisected lattice; the reach bound is a true
// bound on sphere motion.
#include <random>

#include <gtest/gtest.h>

#include "framework/robotics/sphere_collision/sphere_state_validator.hpp"
#include "tests/unit/mbm/panda_fixture.hpp"
#include "tools/bench/mbm_problems.hpp"
#include "tools/bench/mbm_runner.hpp"

namespace ambidex::sphere_collision {
namespace {

class ClearanceTest : public test_support::PandaProblemsTest {};

TEST_F(ClearanceTest, FreeRadiusAgreesWithIsValidAndIsReallyFree) {
  std::mt19937 rng(17);
  SphereStateValidatorParams no_limits;
  no_limits.check_limits = false;  // the promise excludes joint limits
  int valid = 0, positive = 0;
  for (std::size_t k = 0; k < problems_->size(); k += 50) {
    const auto world = bench::WorldOf((*problems_)[k]);
    SphereStateValidator v(robot_->tree, robot_->spheres, world, robot_->chain->dofs(), {},
                           no_limits);
    SphereStateValidator check(robot_->tree, robot_->spheres, world, robot_->chain->dofs(), {},
                               no_limits);
    for (int n = 0; n < 200; ++n) {
      const std::vector<double> q = RandomState(rng);
      std::vector<double> d = RandomState(rng);
      for (int i = 0; i < 7; ++i)
        d[i] -= q[i];
      const double cap = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
      const double tau = v.FreeRadius(q, d, cap);
      ASSERT_EQ(tau >= 0.0, check.IsValid(q)) << "problem " << k << " sample " << n;
      if (tau < 0.0) continue;
      ++valid;
      EXPECT_LE(tau, cap);
      if (tau > 0.0) ++positive;
      // Every state within the proven radius, the two ends included, is free.
      for (int s = -8; s <= 8; ++s) {
        std::vector<double> qs(7);
        for (int i = 0; i < 7; ++i)
          qs[i] = q[i] + tau * (s / 8.0) * d[i];
        EXPECT_TRUE(check.IsValid(qs)) << "problem " << k << " sample " << n << " s " << s;
      }
    }
  }
  EXPECT_GT(valid, 300);
  EXPECT_GT(positive, valid / 2);
}

TEST_F(ClearanceTest, ReachBoundsTheMotionOfEverySphere) {
  // A small joint step moves every sphere centre by at most sum_i reach(l, i) |dq_i| (a
  // property of the model: the double centres).
  SphereStateValidatorParams params;
  params.precision = SpherePrecision::kDouble;
  auto v = std::make_unique<SphereStateValidator>(robot_->tree, robot_->spheres,
                                                  std::make_shared<SphereWorld>(),
                                                  robot_->chain->dofs(), Eigen::VectorXd{}, params);
  std::mt19937 rng(5);
  const auto& links = robot_->spheres->links();
  for (int n = 0; n < 500; ++n) {
    const std::vector<double> q = RandomState(rng);
    std::vector<double> q2 = q;
    std::vector<double> dq(7);
    for (int i = 0; i < 7; ++i) {
      dq[i] = std::uniform_real_distribution<double>(-0.05, 0.05)(rng);
      q2[i] += dq[i];
    }
    v->IsValid(q);
    const std::vector<Eigen::Vector3d> c1 = v->world_centers();
    v->IsValid(q2);
    const std::vector<Eigen::Vector3d> c2 = v->world_centers();
    for (std::size_t g = 0; g < links.size(); ++g) {
      double bound = 0.0;
      for (std::size_t i = 0; i < 7; ++i)
        bound += v->reach(g, i) * std::abs(dq[i]);
      for (std::size_t s = links[g].begin; s < links[g].end; ++s) {
        EXPECT_LE((c2[s] - c1[s]).norm(), bound + 1e-12) << "link group " << g;
      }
    }
  }
}

TEST_F(ClearanceTest, EdgeAnswerEqualsThePlainFineCheckOnRandomEdges) {
  std::mt19937 rng(29);
  std::uint64_t plain_checks = 0, clearance_checks = 0;
  int edges = 0, accepted = 0;
  for (std::size_t k = 0; k < problems_->size(); k += 25) {
    auto states = robot_->MakeValidator(bench::WorldOf((*problems_)[k]));
    // The clearance view shares the validator's buffers and counters.
    SphereClearanceValidator clearance(*states);
    collision::DiscreteMotionValidatorParams plain_params{kDefaultEdgeSpacing,
                                                          collision::StepMetric::kL2};
    plain_params.use_clearance = false;
    collision::DiscreteMotionValidator plain(*states, plain_params);
    ASSERT_TRUE(plain.segment_aware());
    collision::DiscreteMotionValidatorParams fast_params{kDefaultEdgeSpacing,
                                                         collision::StepMetric::kL2};
    fast_params.use_clearance = true;
    auto fast = std::make_unique<collision::DiscreteMotionValidator>(clearance, fast_params);
    ASSERT_TRUE(fast->clearance_aware());
    collision::DiscreteMotionValidatorParams refined_params{kDefaultEdgeSpacing,
                                                            collision::StepMetric::kL2};
    refined_params.use_clearance = true;
    refined_params.refine_levels = 1;
    collision::DiscreteMotionValidator refined(clearance, refined_params);
    collision::DiscreteMotionValidatorParams plain_refined_params = refined_params;
    plain_refined_params.use_clearance = false;
    collision::DiscreteMotionValidator plain_refined(*states, plain_refined_params);
    for (int n = 0; n < 60; ++n) {
      const auto [a, b] = RandomEdge(*states, rng, 0.01, 2.0);
      const std::uint64_t s0 = states->state_checks();
      const bool p = plain.IsValid(a, b);
      const std::uint64_t s1 = states->state_checks();
      const bool f = fast->IsValid(a, b);
      const std::uint64_t s2 = states->state_checks();
      ASSERT_EQ(p, f) << "problem " << k << " edge " << n;
      if (p) {
        plain_checks += s1 - s0;
        clearance_checks += s2 - s1;
      }
      // The refined lattice (2 n states, n = plain.Steps) contains the plain check's states: its
      // answer is every one of the 2 n states checked, so it never accepts what plain rejects.
      const bool r = refined.IsValid(a, b);
      const std::size_t n2 = 2 * plain.Steps(a, b);
      bool all = true;
      std::vector<double> q(7);
      for (std::size_t j = 1; all && j <= n2; ++j) {
        const double t = static_cast<double>(j) * (1.0 / static_cast<double>(n2));
        for (int i = 0; i < 7; ++i)
          q[i] = a[i] + t * (b[i] - a[i]);
        all = states->IsValid(q);
      }
      ASSERT_EQ(r, all) << "problem " << k << " edge " << n;
      ASSERT_EQ(plain_refined.IsValid(a, b), all) << "problem " << k << " edge " << n;
      if (r) {
        ASSERT_TRUE(p);
      }
      ++edges;
      accepted += p;
    }
  }
  EXPECT_GT(accepted, edges / 5);
  EXPECT_LT(accepted, edges);
  // About as many checks as the plain check: the clutter is close (why the mode is opt-in).
  EXPECT_LT(clearance_checks, plain_checks + plain_checks / 2);
  EXPECT_GT(clearance_checks, 0u);
}

}  // namespace
}  // namespace ambidex::sphere_collision
