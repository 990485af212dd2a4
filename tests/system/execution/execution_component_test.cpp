// The Execution component over DDS, in one process on a loopback domain.
//  - With the simulation component (sim time): a path over the left arm's chain, planned from the
//    robot's current belief, is followed to SUCCEEDED and the robot's belief ends at the goal.
//  - Bad requests (NaN waypoint, joints that are no end effector's chain) are answered FAILED
//    with a reason and never move the robot.
//  - Without the simulation (wall clock, joint states from the test): when the joint states stop,
//    the command drops to zero and the status turns FAILED "sensor stream lost".
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "components/execution/component/execution_component.hpp"
#include "components/simulation/component/simulation_component.hpp"
#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/transport/publisher.hpp"
#include "framework/runtime/transport/subscriber.hpp"

namespace ambidex::execution {
namespace {

using namespace std::chrono_literals;
using component::Qos;

constexpr const char* kScene = AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml";
const std::vector<std::string> kLeftArm = {"shoulder_1_left", "shoulder_2_left", "upperarm_left",
                                           "elbow_left",      "underarm_left",   "wrist_1_left",
                                           "wrist_2_left"};

template <class F>
bool WaitFor(F&& condition, std::chrono::milliseconds timeout = 30s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(2ms);
  }
  return true;
}

struct Status {
  std::uint64_t id = 0;
  ambidex_msgs_ExecutionState state = ambidex_msgs_EXEC_IDLE;
  std::string reason;
  double progress = 0.0;
};

class ExecutionDdsTest : public ::testing::Test {
 protected:
  void AddExecution(bool sim_time) {
    component::ComponentOptions options;
    options.name = "execution";
    options.runtime = &runtime_;
    options.parameters["scene"] = std::string(kScene);
    options.parameters["use_sim_time"] = sim_time;
    options.parameters["sensor_timeout_s"] = 0.2;
    execution_ = static_cast<ExecutionComponent*>(
        &runtime_.AddComponent(std::make_unique<ExecutionComponent>(options)));
  }
  void AddSimulation() {
    component::ComponentOptions options;
    options.name = "simulation";
    options.runtime = &runtime_;
    options.parameters["scene"] = std::string(kScene);
    options.parameters["realtime_factor"] = 4.0;
    runtime_.AddComponent(std::make_unique<simulation::SimulationComponent>(options));
  }
  void Start() {
    ASSERT_TRUE(runtime_.ConfigureAll()) << execution_->error_message();
    ASSERT_TRUE(request_.WaitForReaders(1, 5s));
    ASSERT_TRUE(runtime_.ActivateAll());
  }
  void TearDown() override { runtime_.ShutdownAll(); }

  void Poll() {
    status_.Take([&](const ambidex_msgs_ExecutionStatus& m) {
      Status s;
      s.id = m.id;
      s.state = m.state;
      s.reason = msgs::View(m.reason);
      s.progress = m.progress;
      statuses_.push_back(s);
    });
    joints_.Take([&](const ambidex_msgs_JointState& m) {
      const auto names = msgs::ToStrings(m.names);
      const auto position = msgs::View(m.position);
      for (std::size_t c = 0; c < kLeftArm.size(); ++c)
        for (std::size_t i = 0; i < names.size(); ++i)
          if (names[i] == kLeftArm[c]) belief_[c] = position[i];
      have_belief_ = true;
    });
    commands_.Take([&](const ambidex_msgs_JointVelocityCommand& m) {
      last_command_.assign(msgs::View(m.velocity).begin(), msgs::View(m.velocity).end());
      ++command_count_;
    });
  }

  /// The latest status of request `id`, waiting until it satisfies `done`.
  bool WaitForState(std::uint64_t id, ambidex_msgs_ExecutionState state,
                    std::chrono::milliseconds timeout = 30s) {
    return WaitFor(
        [&] {
          Poll();
          for (const Status& s : statuses_)
            if (s.id == id && s.state == state) return true;
          return false;
        },
        timeout);
  }
  const Status* Last(std::uint64_t id) const {
    for (auto it = statuses_.rbegin(); it != statuses_.rend(); ++it)
      if (it->id == id) return &*it;
    return nullptr;
  }

  void Send(std::uint64_t id, const std::vector<std::string>& names,
            const std::vector<std::vector<double>>& waypoints,
            const ambidex_msgs_Pose* planned_target = nullptr) {
    msgs::Sample<ambidex_msgs_ExecuteRequest> r;
    if (planned_target != nullptr) {
      r->has_planned_target = true;
      r->planned_target = *planned_target;
    }
    r->id = id;
    msgs::SetString(r->eef, "left");
    msgs::Assign(r->path.names, names);
    std::vector<double> flat;
    for (const auto& w : waypoints)
      flat.insert(flat.end(), w.begin(), w.end());
    r->path.waypoint_count = static_cast<std::uint32_t>(waypoints.size());
    msgs::Assign(r->path.waypoints, flat);
    r->visual_correction = false;
    r->compliance = true;
    request_.Publish(*r);
  }

  transport::DomainLease lease_ = transport::DomainLease::Acquire();
  component::Runtime runtime_{{.domain_id = lease_.id()}};
  transport::Publisher<ambidex_msgs_ExecuteRequest> request_{
      runtime_.participant(), "execution/request", Qos::Reliable(10)};
  transport::Subscriber<ambidex_msgs_ExecutionStatus> status_{
      runtime_.participant(), "execution/status", Qos::Reliable(100)};
  transport::Subscriber<ambidex_msgs_JointState> joints_{runtime_.participant(),
                                                         "robot/joint_state", Qos::Reliable(10)};
  transport::Subscriber<ambidex_msgs_JointVelocityCommand> commands_{
      runtime_.participant(), "robot/joint_velocity_command", Qos::Reliable(100)};
  ExecutionComponent* execution_ = nullptr;
  std::vector<Status> statuses_;
  std::vector<double> belief_ = std::vector<double>(7, 0.0);
  bool have_belief_ = false;
  std::vector<double> last_command_;
  int command_count_ = 0;
};

TEST_F(ExecutionDdsTest, FollowsAPathToSucceededAndTheRobotEndsAtTheGoal) {
  AddSimulation();
  AddExecution(true);
  Start();
  ASSERT_TRUE(WaitFor([&] {
    Poll();
    return have_belief_;
  }));
  const std::vector<double> start = belief_;
  std::vector<double> mid = start, goal = start;
  mid[1] -= 0.15;  // shoulder_2_left: lift the arm sideways, then bend the elbow
  goal[1] -= 0.15;
  goal[3] -= 0.25;
  Send(7, kLeftArm, {start, mid, goal});
  ASSERT_TRUE(WaitForState(7, ambidex_msgs_EXEC_RUNNING));
  ASSERT_TRUE(WaitForState(7, ambidex_msgs_EXEC_SUCCEEDED)) << (Last(7) ? Last(7)->reason : "");
  EXPECT_DOUBLE_EQ(Last(7)->progress, 1.0);
  // The last status the component sent for the path was the success; the belief is at the goal.
  std::this_thread::sleep_for(100ms);
  Poll();
  for (std::size_t c = 0; c < goal.size(); ++c)
    EXPECT_NEAR(belief_[c], goal[c], 0.01) << kLeftArm[c];
  ASSERT_FALSE(last_command_.empty());
  for (double v : last_command_)
    EXPECT_EQ(v, 0.0);
}

TEST_F(ExecutionDdsTest, BadRequestsFailWithAReasonAndNeverMoveTheRobot) {
  AddSimulation();
  AddExecution(true);
  Start();
  ASSERT_TRUE(WaitFor([&] {
    Poll();
    return have_belief_;
  }));
  std::vector<double> bad = belief_;
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  Send(1, kLeftArm, {belief_, bad});
  ASSERT_TRUE(WaitForState(1, ambidex_msgs_EXEC_FAILED));
  EXPECT_NE(Last(1)->reason.find("upperarm_left"), std::string::npos) << Last(1)->reason;

  std::vector<std::string> wrong = kLeftArm;
  wrong[0] = "shoulder_1_right";
  Send(2, wrong, {belief_, belief_});
  ASSERT_TRUE(WaitForState(2, ambidex_msgs_EXEC_FAILED));
  EXPECT_NE(Last(2)->reason.find("not the chain"), std::string::npos) << Last(2)->reason;

  std::vector<double> far = belief_;
  far[3] = 10.0;  // elbow far outside its limits
  Send(3, kLeftArm, {belief_, far});
  ASSERT_TRUE(WaitForState(3, ambidex_msgs_EXEC_FAILED));

  // A planned target that is no pose (NaN, or a zero quaternion) is refused, naming the field.
  ambidex_msgs_Pose nan_target{{0.5, std::numeric_limits<double>::quiet_NaN(), 1.0}, {0, 0, 0, 1}};
  Send(4, kLeftArm, {belief_, belief_}, &nan_target);
  ASSERT_TRUE(WaitForState(4, ambidex_msgs_EXEC_FAILED));
  EXPECT_NE(Last(4)->reason.find("planned_target"), std::string::npos) << Last(4)->reason;
  ambidex_msgs_Pose zero_quaternion{{0.5, 0.0, 1.0}, {0, 0, 0, 0}};
  Send(5, kLeftArm, {belief_, belief_}, &zero_quaternion);
  ASSERT_TRUE(WaitForState(5, ambidex_msgs_EXEC_FAILED));
  EXPECT_NE(Last(5)->reason.find("planned_target"), std::string::npos) << Last(5)->reason;
  // No request ever ran, so no velocity was ever commanded.
  Poll();
  for (double v : last_command_)
    EXPECT_EQ(v, 0.0);
}

TEST_F(ExecutionDdsTest, LostJointStatesStopTheArmAndFail) {
  AddExecution(false);  // wall clock; this test is the robot
  transport::Publisher<ambidex_msgs_JointState> robot(runtime_.participant(), "robot/joint_state",
                                                      Qos::Reliable(10));
  Start();
  ASSERT_TRUE(robot.WaitForReaders(1, 5s));
  msgs::Sample<ambidex_msgs_JointState> js;
  msgs::Assign(js->names, kLeftArm);
  std::vector<double> q(7, 0.0);
  q[3] = -0.5;
  msgs::Assign(js->position, q);
  std::atomic<bool> publishing{true};
  std::thread sensor([&] {
    while (publishing) {
      robot.Publish(*js);
      std::this_thread::sleep_for(10ms);
    }
  });
  std::vector<double> goal = q;
  goal[3] = -1.2;
  Send(5, kLeftArm, {q, goal});
  const bool running = WaitForState(5, ambidex_msgs_EXEC_RUNNING);
  // The robot never moves (the test does not integrate), so the path cannot end: commands flow.
  const bool commanded = WaitFor([&] {
    Poll();
    for (double v : last_command_)
      if (v != 0.0) return true;
    return false;
  });
  publishing = false;
  sensor.join();
  ASSERT_TRUE(running);
  ASSERT_TRUE(commanded);
  ASSERT_TRUE(WaitForState(5, ambidex_msgs_EXEC_FAILED, 5s));
  EXPECT_NE(Last(5)->reason.find("sensor"), std::string::npos) << Last(5)->reason;
  std::this_thread::sleep_for(50ms);
  Poll();
  for (double v : last_command_)
    EXPECT_EQ(v, 0.0);
}

}  // namespace
}  // namespace ambidex::execution
