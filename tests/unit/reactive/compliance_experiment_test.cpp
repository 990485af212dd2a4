// Issue 5's compliance experiments as a closed loop without DDS: the Simbody ARMAR-III
// (components/simulation, encoder offsets and F/T noise on), the execution loop
// (execution::PathExecutor) and the ComplianceController on the left wrist, all at 100 Hz on
// simulated time.
//  - A 20 N push on the wrist mid-path (ramped over 0.1 s like a hand pressing, held ~1 s): the
//    arm moves away WITH the force while pushed (PAUSED, progress held), then the execution
//    resumes and the path completes.
//  - A collision (a sudden 100 N blow): the arm's joint velocities are ~0 within 50 ms of the
//    onset.
// Also: following the path without any push never yields or stops (the hand's weight and its
// inertial load during the motion are removed).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "components/execution/path_executor.hpp"
#include "components/reactive/compliance_controller.hpp"
#include "components/reactive/servo_acceleration.hpp"
#include "components/simulation/simulator.hpp"
#include "tests/unit/reactive/reactive_fixture.hpp"

namespace ambidex::reactive {
namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kDt = 0.01;     // the loop, the joint state and the wrench all run at 100 Hz
constexpr double kStill = 1e-3;  // [rad/s]: "the arm's velocity is ~0"

execution::ComplianceMode ToExecution(ComplianceMode mode) {
  switch (mode) {
    case ComplianceMode::kYield:
      return execution::ComplianceMode::kYield;
    case ComplianceMode::kStop:
      return execution::ComplianceMode::kStop;
    case ComplianceMode::kIdle:
      break;
  }
  return execution::ComplianceMode::kIdle;
}

/// One record per loop.
struct Sample {
  double time = 0.0;
  ComplianceMode mode = ComplianceMode::kIdle;
  execution::ExecutionState state = execution::ExecutionState::kIdle;
  Vector3d tcp = Vector3d::Zero();  ///< true TCP position in the world
  double max_joint_speed = 0.0;     ///< true, over the arm's joints [rad/s]
  double raw_force = 0.0;           ///< |external force| before the filter [N]
  double progress = 0.0;
  double force_rate = 0.0;
  double speed_after_1ms = 0.0;  ///< max true arm joint speed 1 ms into the step [rad/s]
  double still_at = -1.0;        ///< first servo tick in the step with all arm joints still [s]
};

/// Simulator + PathExecutor + ComplianceController on ARMAR-III's left arm.
class ClosedLoop {
 public:
  /// @param servo_model feed the controller the servo model's joint accelerations (else it
  ///   differences the joint velocities)
  explicit ClosedLoop(ComplianceParams compliance = {}, double joint_speed = 0.3,
                      bool servo_model = true)
      : servo_model_(servo_model),
        sim_(testing::kArmar3Dir + "/armar3.urdf", testing::SimParams(false, 11)),
        map_(robot_.tree, sim_),
        controller_(robot_.tree, robot_.left, sim_.ft_sensor_link(sim_.FtSensorIndex("left")),
                    compliance),
        executor_(robot_.tree, robot_.left, std::nullopt, ExecutorParams(joint_speed)),
        sensor_(sim_.FtSensorIndex("left")) {
    q_ = VectorXd::Zero(robot_.tree.num_dofs());
    qd_ = q_;
    qdd_ = q_;
    previous_qd_ = q_;
    last_command_ = q_;
    q_sim_ = VectorXd::Zero(static_cast<Eigen::Index>(sim_.num_joints()));
    command_ = q_sim_;
    q_arm_ = VectorXd::Zero(7);
    v_arm_ = q_arm_;
    poses_.resize(static_cast<std::size_t>(robot_.tree.num_links()));
  }

  static execution::PathExecutorParams ExecutorParams(double joint_speed) {
    execution::PathExecutorParams p;
    p.follower.cspace_velocity_limits = VectorXd::Constant(7, joint_speed);
    p.follower.workspace_velocity_limit = 0.2;
    p.follower.goal_tolerance = 3e-3;
    p.follower.position_gain = 0.5;  // the joint state is sampled at 100 Hz behind the commands
    p.visual_correction = false;
    return p;
  }

  /// A straight path: two waypoints of the left arm (chain order).
  static std::vector<VectorXd> StraightPath() {
    VectorXd a = testing::Armar3::Bent(), b(7);
    b << 0.6, -0.2, 0.5, -1.3, 0.0, -0.1, 0.3;
    return {a, b};
  }

  void Start() {
    const std::vector<VectorXd> path = StraightPath();
    VectorXd q = VectorXd::Zero(robot_.tree.num_dofs());
    robot_.left.Scatter(path.front(), q);
    map_.ToSim(q, q_sim_);
    sim_.SetJointPositions(q_sim_);
    sim_.Step(kDt);
    ASSERT_TRUE(executor_.StartPath(path, std::nullopt, false)) << executor_.status().reason;
  }

  /// Schedules a force at the left wrist (the hand's origin): `steps` equal increments 10 ms
  /// apart up to `force` (1: a step), ending `duration` after `start`.
  void Push(const Vector3d& force, double start, double duration, int steps) {
    for (int k = 0; k < steps; ++k) {
      simulation::ExternalForce f;
      f.link = "hand_left";
      f.force_world = force / steps;
      f.start_s = start + 0.01 * k;
      f.duration_s = duration - 0.01 * k;
      sim_.ApplyExternalForce(f);
    }
  }

  /// One loop: sensors -> compliance -> executor -> command -> simulate kDt.
  Sample Step() {
    const simulation::JointState& js = sim_.joint_state();
    map_.ToTree(js.position, q_);
    map_.ToTree(js.velocity, qd_);
    robot_.left.Gather(q_, q_arm_);
    const simulation::Wrench& w = sim_.wrench(sensor_);
    // The servo accelerates toward the last command at its limit (simulator's max_acceleration).
    EstimateServoAcceleration(last_command_, previous_qd_, qd_, js.time - previous_time_,
                              sim_.params().max_acceleration, 1.0 / sim_.params().servo_rate_hz,
                              qdd_);
    previous_qd_ = qd_;
    previous_time_ = js.time;
    const ComplianceOutput& out = servo_model_
                                      ? controller_.Update(w.time, w.force, w.torque, q_, qd_, qdd_)
                                      : controller_.Update(w.time, w.force, w.torque, q_, qd_);
    executor_.SetCompliance(ToExecution(out.mode), out.velocity_offset);
    robot_.tree.ForwardKinematics(q_, poses_);
    execution::ExecutorInputs inputs;
    inputs.joint_state_age_s = sim_.time() - js.time;
    inputs.root_in_base = poses_[static_cast<std::size_t>(robot_.left.root_link())];
    const execution::ExecutorStatus& status = executor_.Update(kDt, q_arm_, inputs, v_arm_);
    command_.setZero();
    for (int i = 0; i < 7; ++i)
      command_[map_.SimIndexOfDof(robot_.left.dofs()[i])] = v_arm_[i];
    sim_.CommandJointVelocities(command_);
    map_.ToTree(command_, last_command_);

    Sample s;
    s.time = sim_.time();
    s.mode = out.mode;
    s.state = status.state;
    s.raw_force = out.raw.force.norm();
    s.force_rate = out.force_rate;
    s.progress = status.progress;
    // Simulate the loop period servo tick by servo tick to time the arm's stop to the ms.
    for (int k = 0; k < 10; ++k) {
      sim_.Step(0.001);
      const VectorXd& v = sim_.true_joint_state().velocity;
      double speed = 0.0;
      for (int dof : robot_.left.dofs())
        speed = std::max(speed, std::abs(v[map_.SimIndexOfDof(dof)]));
      if (k == 0) s.speed_after_1ms = speed;
      if (s.still_at < 0.0 && speed < kStill) s.still_at = sim_.time();
      s.max_joint_speed = speed;
    }
    s.tcp = sim_.TrueLinkPose("tcp_left").translation();
    return s;
  }

  simulation::Simulator& sim() { return sim_; }
  const execution::PathExecutor& executor() const { return executor_; }
  const VectorXd& arm() const { return q_arm_; }

 private:
  bool servo_model_ = true;
  testing::Armar3 robot_;
  simulation::Simulator sim_;
  testing::JointMap map_;
  ComplianceController controller_;
  execution::PathExecutor executor_;
  std::size_t sensor_;
  VectorXd q_, qd_, qdd_, previous_qd_, last_command_, q_sim_, command_, q_arm_, v_arm_;
  double previous_time_ = 0.0;
  std::vector<Eigen::Isometry3d> poses_;
};

TEST(ComplianceExperimentTest, FollowingWithoutAPushNeverYieldsOrStops) {
  // Three ways to handle the hand's inertial load while the arm speeds up and slows down at the
  // servo's 10 rad/s^2: the servo model's accelerations (the default of these experiments),
  // differenced joint velocities, and none.
  struct Variant {
    const char* name;
    bool compensate;
    bool servo_model;
  };
  for (const Variant& variant :
       {Variant{"servo model", true, true}, Variant{"differenced velocities", true, false},
        Variant{"none", false, false}}) {
    ComplianceParams params;
    params.compensate_inertia = variant.compensate;
    ClosedLoop loop(params, 0.5, variant.servo_model);
    loop.Start();
    double max_raw = 0.0;
    int yields = 0, stops = 0, steps = 0;
    for (; steps < 1500; ++steps) {
      const Sample s = loop.Step();
      if (s.state == execution::ExecutionState::kSucceeded) break;
      max_raw = std::max(max_raw, s.raw_force);
      yields += s.mode == ComplianceMode::kYield;
      stops += s.mode == ComplianceMode::kStop;
    }
    std::printf(
        "no push, inertial load by %s: max raw external |F| %.2f N while following at up "
        "to 0.5 rad/s; %d yield / %d stop samples\n",
        variant.name, max_raw, yields, stops);
    if (variant.servo_model) {
      EXPECT_EQ(loop.executor().status().state, execution::ExecutionState::kSucceeded);
      EXPECT_EQ(yields, 0);
      EXPECT_EQ(stops, 0);
      EXPECT_LT(max_raw, ComplianceParams{}.force_deadband);
    }
  }
}

TEST(ComplianceExperimentTest, PushMovesTheArmWithTheForceThenThePathCompletes) {
  // 20 N on the left wrist mid-path: backwards (a person pushing the hand away: the issue's
  // figure), sideways and upwards. The sideways and upward yields are slower: at this arm pose
  // they need large joint speeds, and the offset is scaled uniformly into the joint limits.
  struct Case {
    Vector3d push;
    double min_along;  ///< [m] in the ~0.95 s of yielding
  };
  for (const Case& c :
       {Case{Vector3d(-20.0, 0.0, 0.0), 0.06}, Case{Vector3d(0.0, 20.0, 0.0), 0.015},
        Case{Vector3d(0.0, 0.0, 20.0), 0.015}}) {
    ClosedLoop loop;
    loop.Start();
    const double onset = 1.0;
    loop.Push(c.push, onset, 1.0, 10);  // ramped over 0.1 s, held until 2.0 s

    std::optional<Vector3d> tcp_at_yield;
    Vector3d tcp_at_release = Vector3d::Zero();
    double yield_start = -1.0, yield_end = -1.0, progress_at_yield = 0.0;
    double max_progress_drift = 0.0;
    int stops = 0, steps = 0;
    Sample s;
    for (; steps < 2000; ++steps) {
      s = loop.Step();
      if (s.state == execution::ExecutionState::kSucceeded) break;
      stops += s.mode == ComplianceMode::kStop;
      if (s.mode != ComplianceMode::kYield) continue;
      ASSERT_LT(s.time, onset + 1.2) << "still yielding long after the push";
      ASSERT_GT(s.time, onset) << "yielded before the push";
      if (!tcp_at_yield) {
        tcp_at_yield = s.tcp;
        yield_start = s.time;
        progress_at_yield = s.progress;
      }
      EXPECT_EQ(s.state, execution::ExecutionState::kPaused);
      max_progress_drift = std::max(max_progress_drift, std::abs(s.progress - progress_at_yield));
      tcp_at_release = s.tcp;
      yield_end = s.time;
    }
    ASSERT_TRUE(tcp_at_yield.has_value()) << "never yielded";
    EXPECT_EQ(stops, 0) << "a ramped 20 N push is no collision";
    const Vector3d dir = c.push.normalized();
    const Vector3d moved = tcp_at_release - *tcp_at_yield;
    const double along = moved.dot(dir);
    const double across = (moved - along * dir).norm();
    EXPECT_GT(along, c.min_along) << "moved " << moved.transpose();
    EXPECT_LT(across, 0.15 * along) << "moved " << moved.transpose();
    EXPECT_LT(max_progress_drift, 1e-9) << "the path's progress is held while yielding";
    EXPECT_GT(progress_at_yield, 0.1);
    EXPECT_LT(progress_at_yield, 0.9) << "the push came mid-path";
    EXPECT_GT(yield_end, onset + 0.9) << "yielded for the whole push";
    // Then the execution resumes and completes.
    ASSERT_EQ(s.state, execution::ExecutionState::kSucceeded) << "progress " << s.progress;
    EXPECT_LE((loop.arm() - ClosedLoop::StraightPath().back()).lpNorm<Eigen::Infinity>(), 0.02);
    std::printf(
        "20 N push (%+.0f %+.0f %+.0f) N at t = %.2f s: yield %.2f .. %.2f s, TCP moved "
        "%.1f mm along the force (%.1f mm across), progress held at %.2f; path "
        "completed at t = %.2f s\n",
        c.push.x(), c.push.y(), c.push.z(), onset, yield_start, yield_end, 1e3 * along,
        1e3 * across, progress_at_yield, s.time);
  }
}

TEST(ComplianceExperimentTest, CollisionStopsTheArmWithin50ms) {
  // The stop takes one wrench period at most to detect, then the servo brakes at its 10 rad/s^2,
  // so the latency is bounded by 10 ms + v / 10 rad/s^2: within 50 ms for joints up to ~0.4
  // rad/s. The 50 ms claim is asserted for v_c = 0.3; with v_c = 0.5 the bound is asserted (on
  // this path the TCP limit of 0.2 m/s keeps the joints near 0.2 rad/s in both cases).
  for (double joint_speed : {0.3, 0.5}) {
    ClosedLoop loop({}, joint_speed);
    loop.Start();
    const double onset = 1.005;  // between two sensor samples: the worst case of detection
    loop.Push(Vector3d(-100.0, 0.0, 0.0), onset, 0.3, 1);  // a sudden 100 N blow
    double speed_at_onset = 0.0, detected = -1.0, still = -1.0;
    execution::ExecutionState state = execution::ExecutionState::kRunning;
    for (int steps = 0; steps < 300 && still < 0.0; ++steps) {
      const Sample s = loop.Step();
      if (s.time < onset) {
        ASSERT_EQ(s.mode, ComplianceMode::kIdle) << "t " << s.time;
        speed_at_onset = s.max_joint_speed;
      }
      if (detected < 0.0 && s.mode == ComplianceMode::kStop) detected = s.time;
      if (detected >= 0.0) {
        state = s.state;
        still = s.still_at;
      }
    }
    ASSERT_GT(speed_at_onset, 0.1) << "the arm was moving when hit";
    ASSERT_GE(detected, onset) << "never stopped";
    ASSERT_GE(still, onset);
    EXPECT_EQ(state, execution::ExecutionState::kStopped);
    EXPECT_EQ(loop.executor().status().reason, "collision force");
    const double latency = still - onset;
    EXPECT_LE(detected - onset, kDt + 1e-9) << "detected at the first sample after the onset";
    const double braking = speed_at_onset / loop.sim().params().max_acceleration;
    EXPECT_LE(latency, kDt + braking + 0.002);
    if (joint_speed <= 0.3) {
      EXPECT_LE(latency, 0.050) << "detected after " << 1e3 * (detected - onset) << " ms";
    }
    // It stays stopped (latched) after the blow is over.
    for (int k = 0; k < 50; ++k) {
      const Sample s = loop.Step();
      EXPECT_EQ(s.mode, ComplianceMode::kStop);
      EXPECT_LT(s.max_joint_speed, kStill);
    }
    std::printf(
        "collision (100 N step at t = %.3f s, v_c %.1f rad/s, arm at %.2f rad/s): "
        "detected at +%.0f ms (next wrench sample), joints < %.0e rad/s at +%.0f ms "
        "(servo braking alone %.0f ms)\n",
        onset, joint_speed, speed_at_onset, 1e3 * (detected - onset), kStill, 1e3 * latency,
        1e3 * braking);
  }
}

}  // namespace
}  // namespace ambidex::reactive
