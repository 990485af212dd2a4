#pragma once
// ARMAR-III's kinematic tree and end effectors (robots/armar3/), loaded once per test suite: the
// base fixture of the planning tests that plan on the real arm chains.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::planning::testing {

class Armar3Test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tree_ = std::make_unique<model::KinematicTree>(
        model::KinematicTree::FromUrdfFile(AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf"));
    eefs_ = std::make_unique<model::EndEffectorSet>(
        model::EndEffectorSet::Load(AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.eef.yaml", *tree_));
  }
  static void TearDownTestSuite() {
    eefs_.reset();
    tree_.reset();
  }

  static inline std::unique_ptr<model::KinematicTree> tree_;
  static inline std::unique_ptr<model::EndEffectorSet> eefs_;
};

}  // namespace ambidex::planning::testing
