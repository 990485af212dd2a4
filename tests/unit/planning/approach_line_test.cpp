#include "components/motion_planning/approach_line.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "components/motion_planning/random.hpp"
#include "framework/common/error.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "tests/unit/planning/arm_box_checker.hpp"
#include "tests/unit/planning/armar3_test.hpp"

namespace ambidex::planning {
namespace {

/// Valid within the joint limits unless the TCP lies inside a ball (chain root frame).
class TcpBallChecker final : public StateChecker {
 public:
  TcpBallChecker(const model::Chain& chain, Eigen::Vector3d centre, double radius)
      : chain_(chain), centre_(centre), radius_(radius) {}
  bool IsValid(ConstState q) override {
    ++checks_;
    if (!testing::WithinLimits(chain_, q)) return false;
    const Eigen::Map<const Eigen::VectorXd> qm(q.data(), chain_.size());
    return (chain_.TipPose(qm).translation() - centre_).norm() > radius_;
  }
  std::size_t dof() const override { return static_cast<std::size_t>(chain_.size()); }
  std::uint64_t state_checks() const override { return checks_; }
  void ResetCounters() override { checks_ = 0; }
  std::unique_ptr<StateChecker> Clone() const override {
    return std::make_unique<TcpBallChecker>(chain_, centre_, radius_);
  }

 private:
  const model::Chain& chain_;
  Eigen::Vector3d centre_;
  double radius_;
  std::uint64_t checks_ = 0;
};

class ApproachLineTest : public testing::Armar3Test {
 protected:
  static void SetUpTestSuite() {
    Armar3Test::SetUpTestSuite();
    chain_ = std::make_shared<const model::Chain>(eefs_->MakeChain(*tree_, "left", false));
  }
  static void TearDownTestSuite() {
    chain_.reset();
    Armar3Test::TearDownTestSuite();
  }

  /// A configuration drawn within the limits, shrunk towards the middle so that the arm is not
  /// at a stop.
  static std::vector<double> Draw(Rng& rng) {
    std::vector<double> q(static_cast<std::size_t>(chain_->size()));
    for (int i = 0; i < chain_->size(); ++i) {
      const double lo = chain_->lower_limits()[i], hi = chain_->upper_limits()[i];
      const double mid = 0.5 * (lo + hi), half = 0.35 * (hi - lo);
      q[static_cast<std::size_t>(i)] = rng.Uniform(mid - half, mid + half);
    }
    return q;
  }
  /// The first drawn configuration whose 5 cm line is valid without obstacles.
  static std::vector<double> DrawApproachable(Rng& rng) {
    ApproachLine line(chain_, Free());
    for (;;) {
      std::vector<double> q = Draw(rng);
      if (line.IsValid(q)) return q;
    }
  }
  static Eigen::Isometry3d Tcp(ConstState q) {
    return chain_->TipPose(Eigen::Map<const Eigen::VectorXd>(q.data(), chain_->size()));
  }
  static std::unique_ptr<StateChecker> Free() {
    return std::make_unique<testing::ArmBoxChecker>(
        *chain_,
        Eigen::AlignedBox3d(Eigen::Vector3d::Constant(50.0), Eigen::Vector3d::Constant(51.0)), 0.0);
  }

  static inline std::shared_ptr<const model::Chain> chain_;
};

TEST_F(ApproachLineTest, WaypointsFollowTheTcpAxisBackToThePreGraspAtTheDistance) {
  ApproachParams params;
  params.distance = 0.05;
  params.step = 0.01;
  ApproachLine line(chain_, Free(), params);
  Rng rng(7);
  int valid = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const std::vector<double> q = Draw(rng);
    if (!line.IsValid(q)) continue;
    ++valid;
    ASSERT_EQ(line.waypoints(), 6);
    for (std::size_t i = 0; i < q.size(); ++i)
      EXPECT_EQ(line.waypoint(0)[i], q[i]);
    const Eigen::Isometry3d grasp = Tcp(q);
    const Eigen::Vector3d axis = grasp.linear().col(2);
    for (int k = 0; k < line.waypoints(); ++k) {
      const Eigen::Isometry3d tcp = Tcp(line.waypoint(k));
      const Eigen::Vector3d expected = grasp.translation() - axis * (0.01 * k);
      EXPECT_LE((tcp.translation() - expected).norm(), params.position_tolerance + 1e-9)
          << "trial " << trial << " waypoint " << k;
      EXPECT_LE(Eigen::AngleAxisd(tcp.linear().transpose() * grasp.linear()).angle(),
                params.orientation_tolerance + 1e-9);
      if (k > 0) {
        for (int j = 0; j < chain_->size(); ++j)
          EXPECT_LE(std::abs(line.waypoint(k)[j] - line.waypoint(k - 1)[j]), params.max_joint_step);
      }
    }
    EXPECT_NEAR((Tcp(line.pre_grasp()).translation() - grasp.translation()).dot(-axis), 0.05,
                params.position_tolerance);
  }
  // Most drawn arms can back their hand off 5 cm along its axis without a stop or jump.
  EXPECT_GE(valid, 30);
}

TEST_F(ApproachLineTest, WaypointsKeepTheLimitMargin) {
  ApproachParams params;
  params.limit_margin = 0.05;
  ApproachLine line(chain_, Free(), params);
  Rng rng(17);
  int valid = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const std::vector<double> q = Draw(rng);  // 15 % of each range inside: within the margin
    if (!line.IsValid(q)) continue;
    ++valid;
    for (int k = 1; k < line.waypoints(); ++k) {
      for (int i = 0; i < chain_->size(); ++i) {
        EXPECT_GE(line.waypoint(k)[i], chain_->lower_limits()[i] + 0.05 - 1e-12);
        EXPECT_LE(line.waypoint(k)[i], chain_->upper_limits()[i] - 0.05 + 1e-12);
      }
    }
  }
  EXPECT_GE(valid, 25);
  params.limit_margin = -1.0;
  EXPECT_THROW(ApproachLine(chain_, Free(), params), InputError);
}

TEST_F(ApproachLineTest, AnObstacleOnTheLineRefusesTheGraspOneBesideItDoesNot) {
  Rng rng(3);
  const std::vector<double> q = DrawApproachable(rng);
  const Eigen::Isometry3d grasp = Tcp(q);
  const Eigen::Vector3d axis = grasp.linear().col(2);
  const Eigen::Vector3d side = grasp.linear().col(0);
  // A 1 cm ball 3 cm back on the axis: the grasp itself is clear, its approach is not.
  const Eigen::Vector3d on_line = grasp.translation() - 0.03 * axis;
  ApproachLine blocked(chain_, std::make_unique<TcpBallChecker>(*chain_, on_line, 0.01));
  EXPECT_FALSE(blocked.IsValid(q));
  EXPECT_EQ(blocked.waypoints(), 0);
  ApproachLine beside(chain_,
                      std::make_unique<TcpBallChecker>(*chain_, on_line + 0.03 * side, 0.01));
  EXPECT_TRUE(beside.IsValid(q));
  // A shorter line ends before the ball.
  ApproachParams shorter;
  shorter.distance = 0.015;
  EXPECT_TRUE(
      ApproachLine(chain_, std::make_unique<TcpBallChecker>(*chain_, on_line, 0.01), shorter)
          .IsValid(q));
  // An invalid grasp configuration is refused before any line.
  std::vector<double> outside = q;
  outside[0] = chain_->upper_limits()[0] + 0.1;
  EXPECT_FALSE(ApproachLine(chain_, Free()).IsValid(outside));
}

TEST_F(ApproachLineTest, AppendApproachAddsTheLineFromAfterThePreGraspToTheGrasp) {
  Rng rng(11);
  const std::vector<double> q = DrawApproachable(rng);
  ApproachLine line(chain_, Free());
  ASSERT_TRUE(line.IsValid(q));
  std::vector<std::vector<double>> expected;
  for (int k = line.waypoints() - 2; k >= 0; --k)
    expected.emplace_back(line.waypoint(k).begin(), line.waypoint(k).end());
  Path path(q.size());
  path.Append(line.pre_grasp());
  // Recomputed from the grasp configuration alone: the same waypoints (deterministic).
  ApproachLine fresh(chain_, Free());
  ASSERT_TRUE(fresh.AppendApproach(q, path));
  ASSERT_EQ(path.size(), expected.size() + 1);
  for (std::size_t w = 0; w < expected.size(); ++w) {
    for (std::size_t i = 0; i < q.size(); ++i)
      EXPECT_EQ(path[w + 1][i], expected[w][i]);
  }
  for (std::size_t i = 0; i < q.size(); ++i)
    EXPECT_EQ(path.back()[i], q[i]);
  // A clone answers the same.
  const std::unique_ptr<StateChecker> clone = line.Clone();
  EXPECT_TRUE(clone->IsValid(q));
  EXPECT_EQ(clone->dof(), q.size());
}

TEST_F(ApproachLineTest, BadSettingsAreInputErrors) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (ApproachParams p :
       {ApproachParams{.distance = 0.0}, ApproachParams{.distance = nan},
        ApproachParams{.step = -0.01}, ApproachParams{.edge_resolution = 0.0},
        ApproachParams{.max_joint_step = nan}, ApproachParams{.position_tolerance = 0.0},
        ApproachParams{.distance = 1.0, .step = 1e-4}}) {
    EXPECT_THROW(ApproachLine(chain_, Free(), p), InputError);
  }
  EXPECT_THROW(ApproachLine(chain_, nullptr), InputError);
  EXPECT_THROW(ApproachLine(nullptr, Free()), InputError);
}

}  // namespace
}  // namespace ambidex::planning
