#include "framework/robotics/model/chain_reach.hpp"

#include <cmath>
#include <limits>
#include <vector>

namespace ambidex::model {

ReachBall TipReach(const Chain& chain) {
  const int n = chain.size();
  // Prismatic joints at their lower limits; the angles of revolute joints do not matter.
  Eigen::VectorXd q = chain.lower_limits().cwiseMax(-1e9).cwiseMin(1e9);
  Eigen::VectorXd q_hi = chain.upper_limits().cwiseMax(-1e9).cwiseMin(1e9);
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(n) + 1);
  chain.JointLinkPoses(q, poses);
  // A joint whose child frame moves with its own value is prismatic (a revolute joint's child
  // origin lies on its axis).
  std::vector<Eigen::Isometry3d> moved(poses.size());
  ReachBall ball;
  ball.centre = poses[0].translation();
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd q_i = q;
    q_i[i] = q_hi[i];
    chain.JointLinkPoses(q_i, moved);
    const double travel = (moved[static_cast<std::size_t>(i)].translation() -
                           poses[static_cast<std::size_t>(i)].translation())
                              .norm();
    if (travel > 1e-12) {
      // Limits beyond the clamp above count as no limit.
      const bool finite =
          std::abs(chain.lower_limits()[i]) < 1e9 && std::abs(chain.upper_limits()[i]) < 1e9;
      if (!finite) ball.radius = std::numeric_limits<double>::infinity();
      ball.radius += travel;
    }
    ball.radius += (poses[static_cast<std::size_t>(i) + 1].translation() -
                    poses[static_cast<std::size_t>(i)].translation())
                       .norm();
  }
  return ball;
}

}  // namespace ambidex::model
