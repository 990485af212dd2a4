#pragma once
/// @file
/// ARMAR-III as the collision tests that need the real robot load it: the kinematic tree from
/// robots/armar3/armar3.urdf and the end effectors from armar3.eef.yaml, read once per test binary
/// (AMBIDEX_SOURCE_DIR). One place, so every test checks the same model the planner plans with.
#include <string>

#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::collision::testing {

/// The source tree (scenes and robots are read from it).
inline const std::string kSourceRoot = AMBIDEX_SOURCE_DIR;

/// ARMAR-III's tree and end effectors.
struct Armar3 {
  model::KinematicTree tree =
      model::KinematicTree::FromUrdfFile(kSourceRoot + "/robots/armar3/armar3.urdf");
  model::EndEffectorSet eefs =
      model::EndEffectorSet::Load(kSourceRoot + "/robots/armar3/armar3.eef.yaml", tree);
};

/// The one ARMAR-III of this test binary, loaded on first use.
inline const Armar3& GetArmar3() {
  static const Armar3 robot;
  return robot;
}

}  // namespace ambidex::collision::testing
