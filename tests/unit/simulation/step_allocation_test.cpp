// The 1 kHz loop does not allocate: Step() and CommandJointVelocities() with commands, lag, drops,
// pushes and scene contact active. The only allocations are the two temporaries that Simbody 3.7's
// realize(Stage::Acceleration) makes inside calcTreeForwardDynamicsOperator, once per sensor
// sample (100 Hz), not per servo tick. Counts operator new in this test binary.
#include <gtest/gtest.h>

#include "tests/support/allocation_counter.hpp"

#include "components/simulation/simulator.hpp"
#include "tests/unit/simulation/test_urdf.hpp"

namespace ambidex::simulation {
namespace {

/// Allocations during 2 s of simulation with the given sensor rate.
long CountAllocations(double sensor_rate_hz) {
  const std::string urdf = testing::WriteTemp("tree.urdf", testing::TreeUrdf());
  SimulatorParams params;
  params.joint_state_rate_hz = sensor_rate_hz;
  params.wrench_rate_hz = sensor_rate_hz;
  params.command_lag_s = 0.02;
  params.command_drop_probability = 0.1;
  Simulator sim(urdf, params);
  SceneBody wall;
  wall.name = "wall";
  wall.shape = geometry::Shape::Box(0.2, 0.2, 0.2);
  wall.pose.translation() = sim.TrueLinkPose("tcp_left").translation();
  sim.AddSceneBody(wall);  // the left hand is inside it: contact every wrench sample
  sim.ApplyExternalForce({"hand_right", {0, 0, -10}, {0, 0, 0}, 0.0, 10.0});
  Eigen::VectorXd command =
      Eigen::VectorXd::Constant(static_cast<Eigen::Index>(sim.num_joints()), 0.1);
  for (int i = 0; i < 100; ++i) {  // warm up (1 s, one sample at least): scratch buffers grow
    sim.CommandJointVelocities(command);
    sim.Step(0.01);
  }
  const long before = test_support::AllocationCount();
  for (int i = 0; i < 200; ++i) {
    command *= -1.0;
    sim.CommandJointVelocities(command);
    sim.Step(0.01);
  }
  const long allocations = test_support::AllocationCount() - before;
  EXPECT_GT(sim.contact_force(), 0.0);
  return allocations;
}

TEST(StepAllocation, TheServoLoopDoesNotAllocate) {
  // 2000 servo ticks, 2 sensor samples.
  EXPECT_LE(CountAllocations(1.0), 2 * 2);
}

TEST(StepAllocation, SensorSamplesAllocateOnlyInsideSimbody) {
  // 200 samples of joint state, effort, two wrenches and contact.
  EXPECT_LE(CountAllocations(100.0), 2 * 200);
}

}  // namespace
}  // namespace ambidex::simulation
