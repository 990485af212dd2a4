#pragma once
/// @file
/// An estimate of the joints' current accelerations from the last velocity command and the
/// measured velocities, for a stiff, acceleration-limited velocity servo (ARMAR-III's joint
/// controllers, and components/simulation's servo model).
///
/// Why: the hand's inertial load m * a_com reads as an external push of tens of newtons while
/// the arm speeds up or slows down (6.6 kg at ~6 m/s^2). Differencing the 100 Hz joint
/// velocities lags by one sample, which leaves ~20 N at every velocity reversal; the servo
/// model instead tells how each joint is accelerating now: toward the command, at the limit,
/// until it gets there.
#include <Eigen/Core>

namespace ambidex::reactive {

/// The servo's acceleration at its latest tick, per joint: the servo ran n = round(elapsed /
/// servo_period) ticks since the previous sample, each moving the velocity toward `command` by
/// at most max_acceleration * servo_period; replaying the first n - 1 ticks from
/// `previous_velocity` gives the velocity before the last tick, and the measured `velocity`
/// after it, so qdd = (velocity - u_{n-1}) / servo_period, clamped to the limit. Exact for an
/// ideal servo (also on the tick where a ramp ends part-way), robust to a wrong model (the
/// measurement decides).
/// @param command the velocity command the servo has been tracking since the previous sample
/// @param previous_velocity, velocity the measured joint velocities at the previous and this
///   sample [rad/s]
/// @param elapsed time between the two samples [s]
/// @param max_acceleration the servo's acceleration limit [rad/s^2], > 0
/// @param servo_period the servo's tick [s], > 0
/// @pre all sizes equal. Real-time safe.
void EstimateServoAcceleration(const Eigen::Ref<const Eigen::VectorXd>& command,
                               const Eigen::Ref<const Eigen::VectorXd>& previous_velocity,
                               const Eigen::Ref<const Eigen::VectorXd>& velocity, double elapsed,
                               double max_acceleration, double servo_period,
                               Eigen::Ref<Eigen::VectorXd> acceleration);

}  // namespace ambidex::reactive
