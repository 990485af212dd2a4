// The Reactive component on DDS with the simulation component in one process (loopback, own
// domain): a scripted push on the left wrist gives COMPLIANCE_YIELD with an offset that moves the
// TCP along the push; a collision force gives a latched COMPLIANCE_STOP that a new execution
// request releases; a bad scene puts the component into the error state.
#include "components/reactive/component/reactive_component.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "components/simulation/component/simulation_component.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/transport/publisher.hpp"
#include "framework/runtime/transport/subscriber.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::reactive {
namespace {

using namespace std::chrono_literals;
using component::Qos;
using Eigen::Vector3d;
using Eigen::VectorXd;

const std::string kArmar3 = AMBIDEX_SOURCE_DIR "/robots/armar3";

std::string WriteScene() {
  const std::filesystem::path path = test_support::TestTempDir() / "push.yaml";
  std::ofstream(path) << "robot: " << kArmar3 << "/armar3.urdf\n"
                      << "end_effectors: " << kArmar3 << "/armar3.eef.yaml\n"
                      << R"(robot_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
start: {shoulder_1_left: 0.2, shoulder_2_left: -0.4, upperarm_left: 0.2, elbow_left: -0.8,
        underarm_left: -0.3, wrist_1_left: 0.1, wrist_2_left: 0.1}
obstacles: []
objects:
  - {name: far_box, box: [0.05, 0.05, 0.05], pose: {xyz: [3, 3, 0.5], rpy: [0, 0, 0]}}
target: far_box
)";
  return path.string();
}

template <class F>
bool WaitFor(F&& condition, std::chrono::milliseconds timeout = 20s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(2ms);
  }
  return true;
}

/// The latest compliance command per end effector, copied out of DDS.
struct Seen {
  int mode = -1;
  std::vector<std::string> names;
  std::vector<double> offset;
  Vector3d force = Vector3d::Zero();
  long count = 0;
};

class ReactiveComponentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    component::ComponentOptions sim_options;
    sim_options.name = "sim";
    sim_options.runtime = &runtime_;
    sim_options.parameters["scene"] = scene_;
    sim_options.parameters["realtime_factor"] = 4.0;
    sim_ = &static_cast<simulation::SimulationComponent&>(
        runtime_.AddComponent(std::make_unique<simulation::SimulationComponent>(sim_options)));
    component::ComponentOptions options;
    options.name = "reactive";
    options.runtime = &runtime_;
    options.parameters["scene"] = scene_;
    reactive_ = &runtime_.AddComponent(std::make_unique<ReactiveComponent>(options));
    ASSERT_TRUE(runtime_.ConfigureAll()) << sim_->error_message() << reactive_->error_message();
    compliance_ = std::make_unique<transport::Subscriber<ambidex_msgs_ComplianceCommand>>(
        runtime_.participant(), "reactive/compliance", Qos::Reliable(10));
    status_ = std::make_unique<transport::Publisher<ambidex_msgs_ExecutionStatus>>(
        runtime_.participant(), "execution/status", Qos::Reliable(10));
    ASSERT_TRUE(status_->WaitForReaders(1, 5s));
    ASSERT_TRUE(runtime_.ActivateAll());
  }
  void TearDown() override { runtime_.ShutdownAll(); }

  /// Drains the compliance topic into left_ / right_.
  void Take() {
    compliance_->Take([&](const ambidex_msgs_ComplianceCommand& c) {
      Seen& s = msgs::View(c.eef) == "left" ? left_ : right_;
      s.mode = static_cast<int>(c.mode);
      s.names = msgs::ToStrings(c.names);
      s.offset.assign(msgs::View(c.velocity_offset).begin(), msgs::View(c.velocity_offset).end());
      s.force = Vector3d(c.force[0], c.force[1], c.force[2]);
      ++s.count;
    });
  }
  /// Schedules a force on the left hand's origin (the wrist), from `delay` after now: a ramp of
  /// `steps` equal increments, one every 10 ms, up to `force`, then held until `duration` ends.
  void Push(const Vector3d& force, double delay, double duration, int steps) {
    std::mutex m;
    bool done = false;
    sim_->Post([&] {
      simulation::Simulator* s = sim_->simulator();
      const double t0 = s->time() + delay;
      for (int k = 0; k < steps; ++k) {
        simulation::ExternalForce f;
        f.link = "hand_left";
        f.force_world = force / steps;
        f.start_s = t0 + 0.01 * k;
        f.duration_s = duration - 0.01 * k;
        s->ApplyExternalForce(f);
      }
      std::lock_guard lock(m);
      done = true;
    });
    ASSERT_TRUE(WaitFor([&] {
      std::lock_guard lock(m);
      return done;
    }));
  }

  transport::DomainLease lease_ = transport::DomainLease::Acquire();
  component::Runtime runtime_{{.domain_id = lease_.id()}};
  std::string scene_ = WriteScene();
  simulation::SimulationComponent* sim_ = nullptr;
  component::Component* reactive_ = nullptr;
  std::unique_ptr<transport::Subscriber<ambidex_msgs_ComplianceCommand>> compliance_;
  std::unique_ptr<transport::Publisher<ambidex_msgs_ExecutionStatus>> status_;
  Seen left_, right_;
};

TEST_F(ReactiveComponentTest, ScriptedPushOnTheWristYieldsWithAnOffsetAlongThePush) {
  // At rest both hands are monitored and idle: the hands' weights are removed.
  ASSERT_TRUE(WaitFor([&] {
    Take();
    return left_.count > 20 && right_.count > 20;
  })) << reactive_->error_message();
  EXPECT_EQ(left_.mode, ambidex_msgs_COMPLIANCE_IDLE) << "force " << left_.force.transpose();
  EXPECT_EQ(right_.mode, ambidex_msgs_COMPLIANCE_IDLE);
  EXPECT_LT(left_.force.norm(), 2.0);

  const Vector3d push(0.0, 20.0, 0.0);  // 20 N to the robot's left, ramped over 0.1 s
  Push(push, 0.05, 1.5, 10);
  int max_mode = 0;
  ASSERT_TRUE(WaitFor([&] {
    Take();
    max_mode = std::max(max_mode, left_.mode);
    return left_.mode == ambidex_msgs_COMPLIANCE_YIELD && left_.force.y() > 18.5;
  })) << "mode "
      << left_.mode << " force " << left_.force.transpose();
  EXPECT_LT(max_mode, static_cast<int>(ambidex_msgs_COMPLIANCE_STOP)) << "a push is no collision";
  EXPECT_NEAR(left_.force.y(), 20.0, 1.5);
  EXPECT_LT(std::abs(left_.force.x()) + std::abs(left_.force.z()), 3.0);

  // The offset moves the TCP along the push (nobody executes it here, so the arm stays put).
  const model::KinematicTree tree = model::KinematicTree::FromUrdfFile(kArmar3 + "/armar3.urdf");
  const model::EndEffectorSet eefs =
      model::EndEffectorSet::Load(kArmar3 + "/armar3.eef.yaml", tree);
  const model::Chain chain = eefs.MakeChain(tree, "left", false);
  ASSERT_EQ(left_.names, chain.joint_names());
  ASSERT_EQ(left_.offset.size(), 7u);
  VectorXd q = VectorXd::Zero(tree.num_dofs());
  VectorXd arm(7);
  arm << 0.2, -0.4, 0.2, -0.8, -0.3, 0.1, 0.1;
  chain.Scatter(arm, q);
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree.num_links()));
  tree.ForwardKinematics(q, poses);
  Eigen::Matrix<double, 6, Eigen::Dynamic> j(6, 7);
  tree.Jacobian(chain, chain.tip_link(), poses, j);
  const Vector3d v = j.topRows<3>() * Eigen::Map<const VectorXd>(left_.offset.data(), 7);
  EXPECT_GT(v.normalized().dot(push.normalized()), 0.95) << "TCP velocity " << v.transpose();
  EXPECT_GT(v.norm(), 0.03);
  EXPECT_EQ(right_.mode, ambidex_msgs_COMPLIANCE_IDLE) << "the right hand felt nothing";

  // After the push the left hand is idle again.
  ASSERT_TRUE(WaitFor([&] {
    Take();
    return left_.mode == ambidex_msgs_COMPLIANCE_IDLE && left_.force.norm() < 2.0;
  }));
}

TEST_F(ReactiveComponentTest, CollisionStopsLatchedUntilTheNextExecutionRequest) {
  const model::KinematicTree tree = model::KinematicTree::FromUrdfFile(kArmar3 + "/armar3.urdf");
  const model::EndEffectorSet eefs =
      model::EndEffectorSet::Load(kArmar3 + "/armar3.eef.yaml", tree);
  msgs::Sample<ambidex_msgs_ExecutionStatus> status;
  status->id = 1;
  status->state = ambidex_msgs_EXEC_RUNNING;
  msgs::Assign(status->names, eefs.MakeChain(tree, "left", false).joint_names());
  ASSERT_TRUE(WaitFor([&] {
    Take();
    return left_.count > 5;
  }));
  status_->Publish(*status);  // the execution runs the left arm: only the left hand is reported
  ASSERT_TRUE(WaitFor([&] {
    Take();
    return left_.count > 30;
  }));
  right_.count = 0;
  Push(Vector3d(-90.0, 0.0, 0.0), 0.02, 0.1, 1);  // a sudden 90 N blow for 0.1 s
  ASSERT_TRUE(WaitFor([&] {
    Take();
    return left_.mode == ambidex_msgs_COMPLIANCE_STOP;
  }));
  EXPECT_TRUE(
      std::all_of(left_.offset.begin(), left_.offset.end(), [](double v) { return v == 0.0; }));
  // Well after the blow: the force is gone and the hand is still stopped (latched). Waited for
  // in commands, not in wall time: on a loaded machine the simulation runs slower than its
  // realtime_factor, and 300 ms of wall time can end before the 0.1 s blow does.
  ASSERT_TRUE(WaitFor([&] {
    Take();
    return left_.force.norm() < 2.0;
  })) << "the force is gone: "
      << left_.force.transpose();
  const long at_release = left_.count;
  ASSERT_TRUE(WaitFor([&] {
    Take();
    return left_.count > at_release + 20;
  }));
  EXPECT_EQ(left_.mode, ambidex_msgs_COMPLIANCE_STOP);
  EXPECT_LT(left_.force.norm(), 2.0);
  EXPECT_EQ(right_.count, 0) << "the right hand is not executed";
  // A new request releases it.
  status->id = 2;
  status_->Publish(*status);
  ASSERT_TRUE(WaitFor([&] {
    Take();
    return left_.mode == ambidex_msgs_COMPLIANCE_IDLE;
  }));
}

TEST(ReactiveComponentSetupTest, MissingOrBadSceneIsAnError) {
  transport::DomainLease lease = transport::DomainLease::Acquire();
  for (const std::string& scene : {std::string(""), std::string("/nonexistent/scene.yaml")}) {
    component::Runtime runtime({.domain_id = lease.id()});
    component::ComponentOptions options;
    options.name = "reactive";
    options.runtime = &runtime;
    options.parameters["scene"] = scene;
    auto& reactive = runtime.AddComponent(std::make_unique<ReactiveComponent>(options));
    EXPECT_FALSE(runtime.ConfigureAll());
    EXPECT_EQ(reactive.state(), component::State::kError);
    EXPECT_NE(reactive.error_message().find(scene.empty() ? "'scene'" : scene), std::string::npos)
        << reactive.error_message();
  }
}

TEST(ReactiveComponentSetupTest, BadChoiceParameterNamesIt) {
  transport::DomainLease lease = transport::DomainLease::Acquire();
  component::Runtime runtime({.domain_id = lease.id()});
  component::ComponentOptions options;
  options.name = "reactive";
  options.runtime = &runtime;
  options.parameters["scene"] = WriteScene();
  options.parameters["mapping"] = std::string("inverse");
  auto& reactive = runtime.AddComponent(std::make_unique<ReactiveComponent>(options));
  EXPECT_FALSE(runtime.ConfigureAll());
  EXPECT_NE(reactive.error_message().find("'mapping'"), std::string::npos)
      << reactive.error_message();
}

}  // namespace
}  // namespace ambidex::reactive
