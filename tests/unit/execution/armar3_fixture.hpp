#pragma once
// The ARMAR-III right arm chain (shoulder to TCP, without the hip) shared by the execution tests.
#include <string>

#include <Eigen/Core>

#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::execution::testing {

inline const std::string kArmar3Dir = AMBIDEX_SOURCE_DIR "/robots/armar3";

struct Armar3RightArm {
  model::KinematicTree tree = model::KinematicTree::FromUrdfFile(kArmar3Dir + "/armar3.urdf");
  model::EndEffectorSet eefs = model::EndEffectorSet::Load(kArmar3Dir + "/armar3.eef.yaml", tree);
  model::Chain chain = eefs.MakeChain(tree, "right", false);

  /// A bent, well-conditioned arm pose inside the limits.
  static Eigen::VectorXd Bent() {
    Eigen::VectorXd q(7);
    q << 0.2, 0.4, -0.2, -0.8, 0.3, 0.1, 0.1;
    return q;
  }
};

}  // namespace ambidex::execution::testing
