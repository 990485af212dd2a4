#pragma once
/// @file
/// The joint position and velocity limit check that the simulation tests run at every step.
#include <gtest/gtest.h>

#include <cmath>

#include "components/simulation/simulator.hpp"

namespace ambidex::simulation::testing {

/// Checks position and velocity limits on the truth; returns false at the first violation.
inline ::testing::AssertionResult WithinLimits(const Simulator& sim) {
  const JointState& t = sim.true_joint_state();
  for (std::size_t j = 0; j < sim.num_joints(); ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    if (t.position[i] < sim.lower_limits()[i] || t.position[i] > sim.upper_limits()[i]) {
      return ::testing::AssertionFailure()
             << sim.joint_names()[j] << " at " << t.position[i] << " outside ["
             << sim.lower_limits()[i] << ", " << sim.upper_limits()[i] << "] at t=" << t.time;
    }
    if (std::abs(t.velocity[i]) > sim.velocity_limits()[i] + 1e-12) {
      return ::testing::AssertionFailure() << sim.joint_names()[j] << " velocity " << t.velocity[i]
                                           << " above " << sim.velocity_limits()[i];
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace ambidex::simulation::testing
