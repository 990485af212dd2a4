// The simulation component on DDS (loopback, its own domain): commands in, encoder joint states,
// wrist wrenches, the truth and the clock out.
#include "components/simulation/component/simulation_component.hpp"

#include "components/simulation/scene_setup.hpp"
#include "framework/robotics/scene/scene_loader.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <thread>

#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/transport/publisher.hpp"
#include "framework/runtime/transport/subscriber.hpp"
#include "tests/unit/simulation/test_urdf.hpp"

namespace ambidex::simulation {
namespace {

using namespace std::chrono_literals;
using component::Qos;

template <class F>
bool WaitFor(F&& condition, std::chrono::milliseconds timeout = 10s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

class SimulationComponentTest : public ::testing::Test {
 protected:
  transport::DomainLease lease_ = transport::DomainLease::Acquire();
  std::string arm_ = testing::WriteTemp("arm.urdf", testing::ArmUrdf());
  /// Options of a simulation component named "sim" on `runtime`, simulating the test arm.
  component::ComponentOptions ArmOptions(component::Runtime& runtime) const {
    component::ComponentOptions options;
    options.name = "sim";
    options.runtime = &runtime;
    options.parameters["urdf"] = arm_;
    return options;
  }
  /// Adds the arm's simulation, at 5x real time and without encoder noise, and configures it.
  SimulationComponent& AddQuietArm(component::Runtime& runtime) const {
    component::ComponentOptions options = ArmOptions(runtime);
    options.parameters["realtime_factor"] = 5.0;
    options.parameters["encoder_noise_std"] = 0.0;
    options.parameters["encoder_quantum"] = 0.0;
    auto& sim = static_cast<SimulationComponent&>(
        runtime.AddComponent(std::make_unique<SimulationComponent>(options)));
    runtime.ConfigureAll();
    return sim;
  }
};

TEST_F(SimulationComponentTest, FollowsCommandsAndPublishesSensorsAndClock) {
  component::Runtime runtime({.domain_id = lease_.id()});
  SimulationComponent& sim = AddQuietArm(runtime);
  ASSERT_EQ(sim.state(), component::State::kInactive) << sim.error_message();

  transport::Participant& p = runtime.participant();
  transport::Subscriber<ambidex_msgs_JointState> joints(p, "robot/joint_state", Qos::Reliable(10));
  transport::Subscriber<ambidex_msgs_JointState> truth(p, "sim/true_joint_state",
                                                       Qos::Reliable(10));
  transport::Subscriber<ambidex_msgs_Wrench> wrench(p, "robot/wrench_left", Qos::Reliable(10));
  transport::Subscriber<ambidex_msgs_Clock> clock(p, "clock", Qos::BestEffort(1));
  transport::Publisher<ambidex_msgs_JointVelocityCommand> command(p, "robot/joint_velocity_command",
                                                                  Qos::Reliable(10));
  ASSERT_TRUE(command.WaitForReaders(1, 5s));
  ASSERT_TRUE(runtime.ActivateAll());

  msgs::Sample<ambidex_msgs_JointVelocityCommand> cmd;
  msgs::Assign(cmd->names, std::vector<std::string>{"elbow_left"});
  msgs::Assign(cmd->velocity, std::vector<double>{-0.5});
  std::vector<double> seen, real;
  std::vector<std::string> names;
  double force_norm = 0.0;
  std::string wrench_frame;
  std::chrono::nanoseconds sim_time{0};
  const bool moved = WaitFor([&] {
    command.Publish(*cmd);  // a command stream, faster than the watchdog
    joints.Take([&](const ambidex_msgs_JointState& s) {
      names = msgs::ToStrings(s.names);
      seen.assign(msgs::View(s.position).begin(), msgs::View(s.position).end());
    });
    truth.Take([&](const ambidex_msgs_JointState& s) {
      real.assign(msgs::View(s.position).begin(), msgs::View(s.position).end());
    });
    wrench.Take([&](const ambidex_msgs_Wrench& w) {
      force_norm = Eigen::Vector3d(w.force[0], w.force[1], w.force[2]).norm();
      wrench_frame = msgs::View(w.header.frame_id);
    });
    clock.Take([&](const ambidex_msgs_Clock& c) { sim_time = msgs::FromTime(c.sim_time); });
    std::this_thread::sleep_for(2ms);
    return real.size() == 3 && real[1] < -0.2;
  });
  ASSERT_TRUE(moved) << "the elbow follows the command stream";
  EXPECT_EQ(names, (std::vector<std::string>{"shoulder_left", "elbow_left", "wrist_2_left"}));
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_GT(sim_time, 400ms);
  EXPECT_EQ(wrench_frame, "hand_left");
  EXPECT_NEAR(force_norm, 9.81, 0.5) << "the hand's 1 kg, plus noise and motion";
  // The robot's view carries its calibration offsets; the truth does not.
  Simulator* simulator = sim.simulator();
  ASSERT_NE(simulator, nullptr);
  EXPECT_NEAR(seen[0] - real[0], simulator->encoder_offsets()[0], 0.05);
  EXPECT_EQ(real[0], 0.0) << "the shoulder was never commanded";
  EXPECT_NE(seen[0], 0.0);
  runtime.ShutdownAll();
}

/// A rogue participant on the command topic: streams of NaN, infinite, over-the-limit (5 rad/s
/// against 1 rad/s), stale and future-stamped commands never move a joint; each kind is refused
/// and counted. A good command stream after them still moves the elbow.
TEST_F(SimulationComponentTest, RogueCommandsNeverMoveTheJoints) {
  component::Runtime runtime({.domain_id = lease_.id()});
  SimulationComponent& sim = AddQuietArm(runtime);
  ASSERT_EQ(sim.state(), component::State::kInactive) << sim.error_message();
  transport::Participant& p = runtime.participant();
  transport::Subscriber<ambidex_msgs_JointState> truth(p, "sim/true_joint_state",
                                                       Qos::Reliable(10));
  transport::Subscriber<ambidex_msgs_Clock> clock(p, "clock", Qos::BestEffort(1));
  transport::Publisher<ambidex_msgs_JointVelocityCommand> command(p, "robot/joint_velocity_command",
                                                                  Qos::Reliable(10));
  ASSERT_TRUE(command.WaitForReaders(1, 5s));
  ASSERT_TRUE(runtime.ActivateAll());
  std::vector<double> real;
  std::chrono::nanoseconds sim_time{0};
  auto take = [&] {
    truth.Take([&](const ambidex_msgs_JointState& s) {
      real.assign(msgs::View(s.position).begin(), msgs::View(s.position).end());
    });
    clock.Take([&](const ambidex_msgs_Clock& c) { sim_time = msgs::FromTime(c.sim_time); });
  };
  ASSERT_TRUE(WaitFor([&] {
    take();
    return real.size() == 3 && sim_time > 1s;  // past the stale limit of a 1 ns stamp
  }));
  const std::vector<double> start = real;

  const CommandGate* gate = sim.command_gate();
  ASSERT_NE(gate, nullptr);
  struct Rogue {
    CommandFault fault;
    double velocity;
    std::chrono::nanoseconds stamp;  ///< 0: set to the latest clock
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Rogue& rogue :
       {Rogue{CommandFault::kNotFinite, nan, 0ns}, Rogue{CommandFault::kNotFinite, -inf, 0ns},
        Rogue{CommandFault::kOverLimit, 5.0, 0ns}, Rogue{CommandFault::kStale, -0.5, 1ns},
        Rogue{CommandFault::kFromTheFuture, -0.5, 1000000s}}) {
    SCOPED_TRACE(std::string(ToString(rogue.fault)));
    msgs::Sample<ambidex_msgs_JointVelocityCommand> cmd;
    msgs::Assign(cmd->names, std::vector<std::string>{"elbow_left"});
    msgs::Assign(cmd->velocity, std::vector<double>{rogue.velocity});
    const std::uint64_t before = gate->refused(rogue.fault);
    const std::chrono::nanoseconds until = sim_time + 500ms;  // five watchdog periods
    ASSERT_TRUE(WaitFor([&] {
      cmd->header.stamp = msgs::ToTime(rogue.stamp > 0ns ? rogue.stamp : sim_time);
      command.Publish(*cmd);
      std::this_thread::sleep_for(2ms);
      take();
      return sim_time > until;
    }));
    EXPECT_GT(gate->refused(rogue.fault), before);
    ASSERT_EQ(real.size(), start.size());
    for (std::size_t j = 0; j < start.size(); ++j)
      EXPECT_NEAR(real[j], start[j], 1e-9) << j;
  }

  msgs::Sample<ambidex_msgs_JointVelocityCommand> good;
  msgs::Assign(good->names, std::vector<std::string>{"elbow_left"});
  msgs::Assign(good->velocity, std::vector<double>{-0.5});
  EXPECT_TRUE(WaitFor([&] {
    good->header.stamp = msgs::ToTime(sim_time);
    command.Publish(*good);
    std::this_thread::sleep_for(2ms);
    take();
    return real[1] < start[1] - 0.2;
  })) << "a good, stamped command stream moves the elbow";
  runtime.ShutdownAll();
}

TEST_F(SimulationComponentTest, BadUrdfPutsTheComponentIntoTheErrorState) {
  component::Runtime runtime({.domain_id = lease_.id()});
  component::ComponentOptions options;
  options.name = "sim";
  options.runtime = &runtime;
  options.parameters["urdf"] = std::string("/nonexistent/robot.urdf");
  auto& sim = runtime.AddComponent(std::make_unique<SimulationComponent>(options));
  EXPECT_FALSE(runtime.ConfigureAll());
  EXPECT_EQ(sim.state(), component::State::kError);
  EXPECT_NE(sim.error_message().find("/nonexistent/robot.urdf"), std::string::npos)
      << sim.error_message();
}

TEST_F(SimulationComponentTest, EncoderOffsetsParameterSetsTheCalibrationOrNamesTheBadEntry) {
  component::Runtime runtime({.domain_id = lease_.id()});
  component::ComponentOptions options = ArmOptions(runtime);
  options.parameters["encoder_offsets"] = std::vector<std::string>{"elbow_left=0.02"};
  auto& sim = static_cast<SimulationComponent&>(
      runtime.AddComponent(std::make_unique<SimulationComponent>(options)));
  ASSERT_TRUE(runtime.ConfigureAll()) << sim.error_message();
  ASSERT_NE(sim.simulator(), nullptr);
  EXPECT_EQ(sim.simulator()->encoder_offsets()[1], 0.02);
  runtime.ShutdownAll();

  for (const auto& [entry, expected] : std::vector<std::pair<std::string, std::string>>{
           {"elbow_rihgt=0.02", "encoder_offsets: 'elbow_rihgt' is not a joint"},
           {"elbow_left 0.02", "encoder_offsets[0]: 'elbow_left 0.02' is not JOINT=OFFSET"}}) {
    component::Runtime bad_runtime({.domain_id = lease_.id()});
    options.runtime = &bad_runtime;
    options.parameters["encoder_offsets"] = std::vector<std::string>{entry};
    auto& bad = bad_runtime.AddComponent(std::make_unique<SimulationComponent>(options));
    EXPECT_FALSE(bad_runtime.ConfigureAll());
    EXPECT_EQ(bad.state(), component::State::kError);
    EXPECT_NE(bad.error_message().find(expected), std::string::npos) << bad.error_message();
  }
}

// hand_contact: armar3 replaces the URDF hand boxes by the open hand (hand_contact.hpp): a cube
// where the URDF's straight finger box is touches only the URDF hand. A bad value names the field.
TEST_F(SimulationComponentTest, HandContactParameterSelectsTheOpenHandOrNamesTheBadValue) {
  for (const std::string model : {"armar3", "urdf"}) {
    component::Runtime runtime({.domain_id = lease_.id()});
    component::ComponentOptions options = ArmOptions(runtime);
    options.parameters["urdf"] = AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf";
    options.parameters["hand_contact"] = model;
    auto& sim = static_cast<SimulationComponent&>(
        runtime.AddComponent(std::make_unique<SimulationComponent>(options)));
    ASSERT_TRUE(runtime.ConfigureAll()) << sim.error_message();
    Simulator& s = *sim.simulator();
    s.AddSceneBody(SceneBody{
        "cube", geometry::Shape::Box(0.03, 0.03, 0.03),
        s.TrueLinkPose("tcp_left") * Eigen::Translation3d(-0.009, -0.023, 0.03), false, 0.0});
    s.Step(0.01);
    if (model == "armar3") {
      EXPECT_EQ(s.contact_force(), 0.0) << "the open hand leaves the grasp volume free";
    } else {
      EXPECT_GT(s.contact_force(), 10.0) << "the URDF finger box is in the cube";
    }
    runtime.ShutdownAll();
  }
  component::Runtime bad_runtime({.domain_id = lease_.id()});
  component::ComponentOptions options = ArmOptions(bad_runtime);
  options.parameters["hand_contact"] = std::string("mano");
  auto& bad = bad_runtime.AddComponent(std::make_unique<SimulationComponent>(options));
  EXPECT_FALSE(bad_runtime.ConfigureAll());
  EXPECT_EQ(bad.state(), component::State::kError);
  EXPECT_NE(bad.error_message().find("hand_contact: 'mano'"), std::string::npos)
      << bad.error_message();
}

TEST_F(SimulationComponentTest, LoadsTheSceneAndPublishesTrueObjects) {
  testing::WriteTemp("arm.eef.yaml", testing::ArmEef());
  const std::string scene = testing::WriteTemp("scene.yaml", R"(robot: arm.urdf
end_effectors: arm.eef.yaml
robot_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
start: {}
obstacles:
  - {name: table, box: [0.5, 0.5, 0.1], pose: {xyz: [2, 2, 0.5], rpy: [0, 0, 0]}}
objects:
  - {name: can, cylinder: [0.03, 0.1], pose: {xyz: [2, 2, 0.6], rpy: [0, 0, 0]}}
target: can
)");
  component::Runtime runtime({.domain_id = lease_.id()});
  component::ComponentOptions options;
  options.name = "sim";
  options.runtime = &runtime;
  options.parameters["scene"] = scene;
  options.parameters["realtime_factor"] = 5.0;
  runtime.AddComponent(std::make_unique<SimulationComponent>(options));
  ASSERT_TRUE(runtime.ConfigureAll());
  transport::Subscriber<ambidex_msgs_ObjectList> objects(runtime.participant(), "sim/true_objects",
                                                         Qos::Reliable(10));
  ASSERT_TRUE(runtime.ActivateAll());
  std::vector<std::string> names;
  std::vector<double> can;
  ASSERT_TRUE(WaitFor([&] {
    objects.Take([&](const ambidex_msgs_ObjectList& list) {
      names.clear();
      for (const auto& o : msgs::View(list.objects))
        names.emplace_back(msgs::View(o.name));
      if (list.objects._length == 2) {
        const auto& o = list.objects._buffer[1];
        can = {o.pose.position[0],
               o.pose.position[1],
               o.pose.position[2],
               o.pose.orientation[3],
               static_cast<double>(o.shape.kind),
               o.shape.dimensions._buffer[0]};
      }
    });
    return !can.empty();
  }));
  EXPECT_EQ(names, (std::vector<std::string>{"table", "can"}));
  EXPECT_EQ(can, (std::vector<double>{2, 2, 0.6, 1.0,
                                      static_cast<double>(ambidex_msgs_SHAPE_CYLINDER), 0.03}));
  runtime.ShutdownAll();
}

TEST_F(SimulationComponentTest, AMissingEndEffectorFilePutsTheComponentIntoTheErrorState) {
  const std::string scene = testing::WriteTemp("scene_no_eef.yaml", R"(robot: arm.urdf
end_effectors: no_such.eef.yaml
robot_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
start: {}
obstacles: []
objects:
  - {name: can, cylinder: [0.03, 0.1], pose: {xyz: [2, 2, 0.6], rpy: [0, 0, 0]}}
target: can
)");
  component::Runtime runtime({.domain_id = lease_.id()});
  component::ComponentOptions options;
  options.name = "sim";
  options.runtime = &runtime;
  options.parameters["scene"] = scene;
  auto& sim = runtime.AddComponent(std::make_unique<SimulationComponent>(options));
  EXPECT_FALSE(runtime.ConfigureAll());
  EXPECT_EQ(sim.state(), component::State::kError);
  EXPECT_NE(sim.error_message().find("no_such.eef.yaml"), std::string::npos) << sim.error_message();
}

TEST(SceneSetupTest, BuildsTheSceneRobotPoseStartObstaclesAndObjects) {
  const std::string urdf = testing::WriteTemp("arm.urdf", testing::ArmUrdf());
  const std::string file = testing::WriteTemp("scene.yaml", R"(robot: arm.urdf
end_effectors: arm.eef.yaml
robot_pose: {xyz: [1, 2, 0], rpy: [0, 0, 0]}
start: {elbow_left: -0.5}
obstacles:
  - {name: table, box: [0.5, 0.5, 0.1], pose: {xyz: [2, 2, 0.5], rpy: [0, 0, 0]}}
objects:
  - {name: can, cylinder: [0.03, 0.1], pose: {xyz: [2, 2, 0.6], rpy: [0, 0, 0]}}
target: can
)");
  const auto sim = MakeSimulator(scene::LoadScene(file), SimulatorParams{}, 0.4);
  EXPECT_EQ(sim->true_joint_state().position[1], -0.5);
  EXPECT_LT((sim->TrueLinkPose("base_link").translation() - Eigen::Vector3d(1, 2, 0)).norm(),
            1e-12);
  ASSERT_EQ(sim->num_scene_bodies(), 2u);
  EXPECT_EQ(sim->scene_body(0).name, "table");
  EXPECT_FALSE(sim->scene_body(0).graspable);
  EXPECT_TRUE(sim->scene_body(1).graspable);
  EXPECT_EQ(sim->scene_body(1).mass, 0.4);
  EXPECT_LT((sim->SceneBodyPose(1).translation() - Eigen::Vector3d(2, 2, 0.6)).norm(), 1e-12);

  const std::string bad = testing::WriteTemp("bad_scene.yaml", R"(robot: arm.urdf
end_effectors: arm.eef.yaml
robot_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
start: {no_such_joint: 0.1}
obstacles: []
objects:
  - {name: can, cylinder: [0.03, 0.1], pose: {xyz: [2, 2, 0.6], rpy: [0, 0, 0]}}
target: can
)");
  try {
    MakeSimulator(scene::LoadScene(bad), SimulatorParams{});
    ADD_FAILURE() << "no error for an unknown start joint";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_scene.yaml:4:"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ambidex::simulation
