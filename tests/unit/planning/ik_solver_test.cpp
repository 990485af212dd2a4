#include "components/motion_planning/ik_solver.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "framework/common/error.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "tests/unit/planning/armar3_test.hpp"

namespace ambidex::planning {
namespace {

using namespace std::chrono_literals;

class IkSolverTest : public testing::Armar3Test {
 protected:
  /// 5 m in front of the robot: out of reach of every chain.
  static Eigen::Isometry3d OutOfReach() {
    Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
    far.translation() = Eigen::Vector3d(5.0, 0.0, 0.0);
    return far;
  }

  static Eigen::VectorXd RandomInLimits(const model::Chain& chain, Rng& rng) {
    Eigen::VectorXd q(chain.size());
    for (int i = 0; i < chain.size(); ++i) {
      q[i] = rng.Uniform(chain.lower_limits()[i], chain.upper_limits()[i]);
    }
    return q;
  }
};

// Rejects every configuration whose first joint is above a threshold.
class FirstJointBelow final : public StateChecker {
 public:
  FirstJointBelow(std::size_t dof, double limit) : dof_(dof), limit_(limit) {}
  bool IsValid(ConstState q) override {
    ++checks_;
    return q[0] < limit_;
  }
  std::size_t dof() const override { return dof_; }
  std::uint64_t state_checks() const override { return checks_; }
  void ResetCounters() override { checks_ = 0; }
  std::unique_ptr<StateChecker> Clone() const override {
    return std::make_unique<FirstJointBelow>(dof_, limit_);
  }

 private:
  std::size_t dof_;
  double limit_;
  std::uint64_t checks_ = 0;
};

TEST_F(IkSolverTest, SolvesRandomReachablePosesOfBothArmsWithAndWithoutHip) {
  for (const char* eef : {"left", "right"}) {
    for (bool hip : {false, true}) {
      const model::Chain chain = eefs_->MakeChain(*tree_, eef, hip);
      IkSolver solver(chain);
      Rng rng(hip ? 5 : 6);
      const std::vector<double> start(static_cast<std::size_t>(chain.size()), 0.0);
      constexpr int kPoses = 300;
      int solved = 0;
      for (int t = 0; t < kPoses; ++t) {
        const Eigen::Isometry3d target = chain.TipPose(RandomInLimits(chain, rng));
        const IkResult r = solver.Solve(target, start, TerminationCondition::After(2s));
        if (r.status != PlannerStatus::kExactSolution) continue;
        ++solved;
        // Independent check of the answer: FK of the returned q, and the limits.
        const Eigen::Map<const Eigen::VectorXd> q(r.q.data(), chain.size());
        const Eigen::Isometry3d tip = chain.TipPose(q);
        EXPECT_LE((tip.translation() - target.translation()).norm(), 1e-3 + 1e-12);
        EXPECT_LE(Eigen::AngleAxisd(tip.linear().transpose() * target.linear()).angle(),
                  0.02 + 1e-12);
        EXPECT_TRUE((q.array() >= chain.lower_limits().array()).all());
        EXPECT_TRUE((q.array() <= chain.upper_limits().array()).all());
      }
      EXPECT_GE(solved, kPoses * 98 / 100) << eef << (hip ? " with hip" : "");
    }
  }
}

TEST_F(IkSolverTest, PosesWithJointsAtTheirLimitsNeedFewAttempts) {
  // Targets from configurations with two random joints at a limit (a wrist at its stop, the pose
  // of a grasp at the edge of the workspace). Joints the step would push past their limits are
  // held, so the descent keeps moving the others instead of stalling at the stop: nearly every
  // target is reached, in about one or two attempts on average.
  for (const char* eef : {"left", "right"}) {
    const model::Chain chain = eefs_->MakeChain(*tree_, eef, false);
    IkSolver solver(chain);
    Rng rng(eef[0] == 'l' ? 11 : 12);
    const std::vector<double> start(static_cast<std::size_t>(chain.size()), 0.0);
    constexpr int kPoses = 300;
    int solved = 0;
    int attempts = 0;
    for (int t = 0; t < kPoses; ++t) {
      Eigen::VectorXd q = RandomInLimits(chain, rng);
      for (int k = 0; k < 2; ++k) {
        const auto i = static_cast<Eigen::Index>(rng.UniformIndex(chain.size()));
        q[i] = rng.Bernoulli(0.5) ? chain.lower_limits()[i] : chain.upper_limits()[i];
      }
      const IkResult r = solver.Solve(chain.TipPose(q), start, TerminationCondition::After(2s));
      if (r.status != PlannerStatus::kExactSolution) continue;
      ++solved;
      attempts += r.attempts;
    }
    EXPECT_GE(solved, kPoses * 97 / 100) << eef;
    EXPECT_LE(static_cast<double>(attempts) / solved, 2.5) << eef;
  }
}

TEST_F(IkSolverTest, SolutionsKeepTheLimitMarginInsideEveryLimit) {
  // Targets from configurations inside the shrunk limits, some with joints at the shrunk limit:
  // every solution keeps the margin, and most targets are still reached. A margin wider than half
  // a joint's range puts that joint in the middle of its range.
  const model::Chain chain = eefs_->MakeChain(*tree_, "left", false);
  IkParams params;
  params.limit_margin = 0.05;
  IkSolver solver(chain, params);
  Rng rng(5);
  const std::vector<double> start(static_cast<std::size_t>(chain.size()), 0.0);
  int solved = 0;
  for (int t = 0; t < 100; ++t) {
    Eigen::VectorXd q(chain.size());
    for (int i = 0; i < chain.size(); ++i) {
      const double lo = chain.lower_limits()[i] + 0.05, hi = chain.upper_limits()[i] - 0.05;
      q[i] = rng.Bernoulli(0.2) ? (rng.Bernoulli(0.5) ? lo : hi) : rng.Uniform(lo, hi);
    }
    const IkResult r = solver.Solve(chain.TipPose(q), start, TerminationCondition::After(2s));
    if (r.status != PlannerStatus::kExactSolution) continue;
    ++solved;
    for (int i = 0; i < chain.size(); ++i) {
      EXPECT_GE(r.q[static_cast<std::size_t>(i)], chain.lower_limits()[i] + 0.05 - 1e-12);
      EXPECT_LE(r.q[static_cast<std::size_t>(i)], chain.upper_limits()[i] - 0.05 + 1e-12);
    }
  }
  EXPECT_GE(solved, 90);
  // A margin wider than every range: every joint in its middle.
  IkParams one;
  one.max_attempts = 1;
  one.max_iterations = 1;
  one.limit_margin = 10.0;
  IkSolver middle(chain, one);
  Eigen::VectorXd mid(chain.size());
  for (int i = 0; i < chain.size(); ++i)
    mid[i] = 0.5 * (chain.lower_limits()[i] + chain.upper_limits()[i]);
  const IkResult centred = middle.Solve(chain.TipPose(mid), start);
  ASSERT_EQ(centred.status, PlannerStatus::kExactSolution);
  for (int i = 0; i < chain.size(); ++i)
    EXPECT_NEAR(centred.q[static_cast<std::size_t>(i)], mid[i], 1e-12);
  for (const double bad :
       {-0.01, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    IkParams p;
    p.limit_margin = bad;
    EXPECT_THROW(IkSolver(chain, p), InputError) << bad;
  }
}

TEST_F(IkSolverTest, OnlyValidSolutionsAreReturned) {
  const model::Chain chain = eefs_->MakeChain(*tree_, "right", false);
  // Seek solutions with the first joint below the midpoint of its range.
  const double mid = 0.5 * (chain.lower_limits()[0] + chain.upper_limits()[0]);
  FirstJointBelow validity(static_cast<std::size_t>(chain.size()), mid);
  IkSolver solver(chain, {}, &validity);
  Rng rng(3);
  int solved = 0;
  int rejected = 0;
  for (int t = 0; t < 100; ++t) {
    Eigen::VectorXd q = RandomInLimits(chain, rng);
    q[0] = rng.Uniform(chain.lower_limits()[0], mid);  // a valid solution exists
    const std::vector<double> start(static_cast<std::size_t>(chain.size()), 0.0);
    const IkResult r = solver.Solve(chain.TipPose(q), start);
    rejected += r.rejected;
    if (r.status == PlannerStatus::kExactSolution) {
      ++solved;
      EXPECT_LT(r.q[0], mid);
    }
  }
  EXPECT_GE(solved, 90);
  EXPECT_GT(validity.state_checks(), 0u);
}

TEST_F(IkSolverTest, UnreachableTargetSpendsTheBudgetAndReportsNoSolution) {
  const model::Chain chain = eefs_->MakeChain(*tree_, "left", false);
  IkParams params;
  params.max_attempts = 20;
  IkSolver solver(chain, params);
  const Eigen::Isometry3d far = OutOfReach();
  const std::vector<double> start(static_cast<std::size_t>(chain.size()), 0.0);
  const IkResult r = solver.Solve(far, start);
  EXPECT_EQ(r.status, PlannerStatus::kNoIkSolution);
  EXPECT_EQ(r.attempts, 20);
  EXPECT_EQ(ToString(r.status), "no_ik_solution");
  params.max_attempts = 1 << 30;
  IkSolver patient(chain, params);
  EXPECT_EQ(patient.Solve(far, start, TerminationCondition::After(20ms)).status,
            PlannerStatus::kTimeout);
  EXPECT_THROW(solver.Solve(far, std::vector<double>{0.0}), InputError);
  params.position_tolerance = 0.0;
  EXPECT_THROW(IkSolver(chain, params), InputError);
}

TEST_F(IkSolverTest, SolveAttemptsMakesOnlyItsRangeOfTheBudget) {
  const model::Chain chain = eefs_->MakeChain(*tree_, "left", false);
  IkParams params;
  params.max_attempts = 20;
  IkSolver solver(chain, params);
  const Eigen::Isometry3d far = OutOfReach();
  const std::vector<double> start(static_cast<std::size_t>(chain.size()), 0.0);
  std::vector<double> out(start.size());
  EXPECT_EQ(solver.SolveAttempts(far, start, out, {}, 0, 1).attempts, 1);
  EXPECT_EQ(solver.SolveAttempts(far, start, out, {}, 1, 19).attempts, 19);
  EXPECT_EQ(solver.SolveAttempts(far, start, out, {}, 15, 10).attempts, 5);  // clipped to 20
  const IkResult none = solver.SolveAttempts(far, start, out, {}, 20, 5);
  EXPECT_EQ(none.attempts, 0);
  EXPECT_EQ(none.status, PlannerStatus::kNoIkSolution);
  // Attempt 0 is the descent from the start: the same answer as a full solve's first attempt.
  const Eigen::VectorXd q0 = Eigen::VectorXd::Constant(chain.size(), 0.2);
  const Eigen::Isometry3d reachable = chain.TipPose(q0);
  std::vector<double> near(static_cast<std::size_t>(chain.size()), 0.25);
  IkSolver a(chain, params);
  IkSolver b(chain, params);
  std::vector<double> qa(near.size()), qb(near.size());
  const IkResult ra = a.SolveAttempts(reachable, near, qa, {}, 0, 1);
  const IkResult rb = b.SolveInto(reachable, near, qb);
  ASSERT_EQ(ra.status, PlannerStatus::kExactSolution);
  ASSERT_EQ(rb.status, PlannerStatus::kExactSolution);
  EXPECT_EQ(rb.attempts, 1);
  EXPECT_EQ(qa, qb);
}

TEST_F(IkSolverTest, SameSeedSameSolution) {
  const model::Chain chain = eefs_->MakeChain(*tree_, "right", true);
  Rng rng(17);
  const Eigen::Isometry3d target = chain.TipPose(RandomInLimits(chain, rng));
  const std::vector<double> start(static_cast<std::size_t>(chain.size()), 0.0);
  IkParams params;
  params.seed = 9;
  IkSolver a(chain, params), b(chain, params);
  const IkResult ra = a.Solve(target, start);
  const IkResult rb = b.Solve(target, start);
  ASSERT_EQ(ra.status, PlannerStatus::kExactSolution);
  EXPECT_EQ(ra.q, rb.q);
  EXPECT_EQ(ra.iterations, rb.iterations);
}

}  // namespace
}  // namespace ambidex::planning
