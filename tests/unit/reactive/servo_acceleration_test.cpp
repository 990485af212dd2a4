// EstimateServoAcceleration against an ideal acceleration-limited velocity servo: ramping, a ramp
// that ends part-way through the last tick, already at the command, and a wrong model (the
// measurement decides, clamped to the limit).
#include "components/reactive/servo_acceleration.hpp"

#include <algorithm>

#include <gtest/gtest.h>

namespace ambidex::reactive {
namespace {

/// Runs the ideal servo for `ticks` ticks of 1 ms at 10 rad/s^2; returns the last tick's accel.
double Servo(double& u, double command, int ticks) {
  double a = 0.0;
  for (int k = 0; k < ticks; ++k) {
    const double next = u + std::clamp(command - u, -0.01, 0.01);
    a = (next - u) / 0.001;
    u = next;
  }
  return a;
}

TEST(ServoAccelerationTest, MatchesTheIdealServoOnEveryTick) {
  // Joint 0 ramps the whole sample, joint 1's ramp ends 0.4 ms into the last tick, joint 2 got
  // there long ago, joint 3 brakes.
  const Eigen::Vector4d previous(0.0, 0.0, 0.2, 0.3), command(0.5, 0.094, 0.2, -0.3);
  Eigen::Vector4d now = previous, expected;
  for (int i = 0; i < 4; ++i)
    expected[i] = Servo(now[i], command[i], 10);
  Eigen::VectorXd qdd(4);
  EstimateServoAcceleration(command, previous, now, 0.01, 10.0, 0.001, qdd);
  EXPECT_NEAR(expected[1], 4.0, 1e-9) << "the partial last tick of joint 1";
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(qdd[i], expected[i], 1e-9) << "joint " << i;
  EXPECT_NEAR(qdd[0], 10.0, 1e-9);
  EXPECT_NEAR(qdd[2], 0.0, 1e-12);
  EXPECT_NEAR(qdd[3], -10.0, 1e-9);
}

TEST(ServoAccelerationTest, TheMeasurementDecidesAndTheLimitHolds) {
  // The joint did not move although commanded (blocked): the estimate is 0, not the model's 10.
  Eigen::VectorXd qdd(1);
  EstimateServoAcceleration(Eigen::VectorXd::Constant(1, 0.5), Eigen::VectorXd::Zero(1),
                            Eigen::VectorXd::Constant(1, 0.09), 0.01, 10.0, 0.001, qdd);
  EXPECT_NEAR(qdd[0], 0.0, 1e-9);
  // A jump the servo cannot make is clamped to the limit.
  EstimateServoAcceleration(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1),
                            Eigen::VectorXd::Constant(1, 1.0), 0.01, 10.0, 0.001, qdd);
  EXPECT_NEAR(qdd[0], 10.0, 1e-12);
}

}  // namespace
}  // namespace ambidex::reactive
