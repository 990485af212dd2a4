// The watchdog stop monitor on the simulator: commands that stop while the arm moves are reported,
// with the time from the last command to the joints standing still; an arm that is idle when the
// watchdog engages, or whose commands come back first, reports no stop.
#include "components/simulation/watchdog_stop.hpp"

#include <gtest/gtest.h>

#include "components/simulation/simulator.hpp"
#include "tests/unit/simulation/test_urdf.hpp"

namespace ambidex::simulation {
namespace {

struct StopRun {
  int engaged = 0, still = 0;
  double stop_time = -1.0, engaged_at = -1.0;
};

// Commands `velocity` on the first joint every step for `command_s`, then nothing for `quiet_s`,
// feeding the monitor after every step.
StopRun CommandThenStop(Simulator& sim, WatchdogStopMonitor& monitor, double velocity,
                        double command_s, double quiet_s, double dt = 0.002) {
  StopRun run;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(sim.num_joints()));
  v[0] = velocity;
  const double end_commands = sim.time() + command_s, end = end_commands + quiet_s;
  while (sim.time() < end - 1e-9) {
    if (sim.time() < end_commands - 1e-9) sim.CommandJointVelocities(v);
    sim.Step(dt);
    const double speed = sim.true_joint_state().velocity.cwiseAbs().maxCoeff();
    switch (monitor.Update(sim.time(), sim.watchdog_active(), speed, sim.last_command_time())) {
      case WatchdogEvent::kEngagedInMotion:
        ++run.engaged;
        run.engaged_at = sim.time();
        break;
      case WatchdogEvent::kStill:
        ++run.still;
        run.stop_time = monitor.stop_time();
        break;
      case WatchdogEvent::kNone:
        break;
    }
  }
  return run;
}

SimulatorParams Params() {
  SimulatorParams p;
  p.watchdog_s = 0.1;
  p.max_acceleration = 4.0;
  p.command_lag_s = 0.0;
  p.command_drop_probability = 0.0;
  return p;
}

TEST(WatchdogStop, CommandsThatStopMidMotionAreReportedWithTheTimeToStandStill) {
  Simulator sim(testing::WriteTemp("watchdog_arm.urdf", testing::ArmUrdf()), Params());
  WatchdogStopMonitor monitor;
  const StopRun run = CommandThenStop(sim, monitor, 0.8, 0.5, 1.0);
  EXPECT_EQ(run.engaged, 1);
  EXPECT_EQ(run.still, 1);
  EXPECT_NEAR(monitor.speed_at_engage(), 0.8, 0.05);
  // The watchdog waits watchdog_s, then the servo brakes at max_acceleration: 0.8 / 4 = 0.2 s.
  EXPECT_GE(run.stop_time, 0.1 + 0.2 - 0.01);
  EXPECT_LE(run.stop_time, 0.1 + 0.2 + 0.05);
  EXPECT_EQ(monitor.episodes(), 1u);
}

TEST(WatchdogStop, AnIdleArmOrCommandsThatComeBackReportNoStop) {
  Simulator sim(testing::WriteTemp("watchdog_arm2.urdf", testing::ArmUrdf()), Params());
  WatchdogStopMonitor monitor;
  // Zero commands that end: the arm stands still when the watchdog engages.
  StopRun run = CommandThenStop(sim, monitor, 0.0, 0.3, 0.5);
  EXPECT_EQ(run.engaged + run.still, 0);
  // A gap of 0.15 s: the watchdog engages in motion, the commands return before it stood still.
  run = CommandThenStop(sim, monitor, 0.8, 0.5, 0.15);
  EXPECT_EQ(run.engaged, 1);
  run = CommandThenStop(sim, monitor, 0.8, 0.5, 0.0);
  EXPECT_EQ(run.still, 0) << "the commands came back before the joints stood still";
  EXPECT_EQ(monitor.episodes(), 1u);
}

}  // namespace
}  // namespace ambidex::simulation
