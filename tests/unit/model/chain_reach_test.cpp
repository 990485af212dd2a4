/// model::TipReach: every configuration within the limits keeps the tip inside the ball (toy arm
/// with a prismatic joint, ARMAR-III's arms with and without the hip), and the ball is not loose
/// for a revolute arm (a stretched configuration comes close to its surface).
#include "framework/robotics/model/chain_reach.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "framework/robotics/model/chain.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "tests/unit/model/toy_urdf.hpp"

namespace ambidex::model {
namespace {

const std::string kArmar = AMBIDEX_SOURCE_DIR "/robots/armar3/armar3";

/// The largest distance of the tip from the ball's centre over `samples` uniform configurations,
/// failing the test when one lies outside the ball.
double SampledReach(const Chain& chain, const ReachBall& ball, int samples, unsigned seed) {
  std::mt19937_64 rng(seed);
  double farthest = 0.0;
  Eigen::VectorXd q(chain.size());
  for (int k = 0; k < samples; ++k) {
    for (int i = 0; i < chain.size(); ++i) {
      const double lo = std::max(chain.lower_limits()[i], -std::numbers::pi);
      const double hi = std::min(chain.upper_limits()[i], std::numbers::pi);
      q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    const Eigen::Vector3d tip = chain.TipPose(q).translation();
    EXPECT_TRUE(ball.Contains(tip, 1e-9))
        << "sample " << k << " is " << (tip - ball.centre).norm() - ball.radius << " m outside";
    farthest = std::max(farthest, (tip - ball.centre).norm());
  }
  return farthest;
}

TEST(ChainReach, ToyArmWithAPrismaticJointStaysInside) {
  const auto tree = KinematicTree::FromUrdfString(kToyUrdf, "toy.urdf");
  const Chain chain = Chain::FromLinks(tree, "base", "e");
  const ReachBall ball = TipReach(chain);
  EXPECT_TRUE(std::isfinite(ball.radius));
  // The prismatic joint's 0.3 m of travel is part of the radius.
  EXPECT_GT(ball.radius, 0.3);
  SampledReach(chain, ball, 5000, 1);
}

TEST(ChainReach, ChainThatStartsAtAPrismaticJointStaysInside) {
  const auto tree = KinematicTree::FromUrdfString(kToyUrdf, "toy.urdf");
  const Chain chain = Chain::FromLinks(tree, "b", "e");  // j3 (prismatic), then j4
  const ReachBall ball = TipReach(chain);
  EXPECT_GE(ball.radius, 0.3);  // at least the travel
  SampledReach(chain, ball, 5000, 4);
}

TEST(ChainReach, Armar3ArmsAndHipStayInsideAndTheBallIsTight) {
  const auto tree = KinematicTree::FromUrdfFile(kArmar + ".urdf");
  const auto eefs = EndEffectorSet::Load(kArmar + ".eef.yaml", tree);
  for (const EndEffector& e : eefs.end_effectors()) {
    for (const bool hip : {false, true}) {
      const Chain chain = eefs.MakeChain(tree, e.name, hip);
      const ReachBall ball = TipReach(chain);
      const double farthest = SampledReach(chain, ball, 20000, hip ? 2 : 3);
      // Random samples rarely stretch the arm fully; still they come within 15 % of the bound.
      EXPECT_GT(farthest, 0.85 * ball.radius) << e.name << (hip ? " with hip" : "");
      EXPECT_LT(ball.radius, 1.5) << e.name;  // an arm, not the whole robot
    }
  }
}

}  // namespace
}  // namespace ambidex::model
