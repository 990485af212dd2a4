// The hands over DDS, in one process (the simulation component and this test's own reader and
// writer on a loopback domain): ARMAR-III with a box 1 cm in front of its right TCP. HAND_CLOSE on
// "right" grasps the box after hand_close_s, lifting the arm with velocity commands raises the box
// in sim/true_objects; a close of the left hand (nothing within reach) closes on nothing; an
// unknown end effector is rejected without changing any hand; HAND_OPEN releases the box.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <thread>

#include <unistd.h>

#include "components/simulation/component/simulation_component.hpp"
#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/transport/publisher.hpp"
#include "framework/runtime/transport/subscriber.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::simulation {
namespace {

using namespace std::chrono_literals;
using component::Qos;

constexpr const char* kUrdf = AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf";
constexpr const char* kEef = AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.eef.yaml";
constexpr double kCloseS = 0.3;  // hand_close_s [s of simulation time]

template <class F>
bool WaitFor(F&& condition, std::chrono::milliseconds timeout = 20s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(1ms);
  }
  return true;
}

/// One HandState, copied out of the DDS sample.
struct Hand {
  double t = 0.0;
  bool closed = false;
  std::string object;
  std::uint64_t id = 0;
};

/// A scene file with ARMAR-III at the origin and a 6 cm box whose near face is 1 cm in front of
/// the right TCP at q = 0 (TCP z = the approach direction, the box on it).
std::string WriteScene() {
  const Eigen::Isometry3d tcp = Simulator(kUrdf).TrueLinkPose("tcp_right");
  const Eigen::Vector3d box = tcp.translation() + 0.04 * tcp.linear().col(2);
  const auto path = test_support::TestTempDir() / "hand_scene.yaml";
  std::ofstream(path) << "robot: " << kUrdf << "\nend_effectors: " << kEef
                      << "\nrobot_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}\nstart: {}\n"
                      << "obstacles: []\nobjects:\n  - {name: box, box: [0.06, 0.06, 0.06], "
                      << "pose: {xyz: [" << box.x() << ", " << box.y() << ", " << box.z()
                      << "], rpy: [0, 0, 0]}}\ntarget: box\n";
  return path.string();
}

class HandSystemTest : public ::testing::Test {
 protected:
  void SetUp() override {
    component::ComponentOptions options;
    options.name = "sim";
    options.runtime = &runtime_;
    options.parameters["scene"] = WriteScene();
    options.parameters["realtime_factor"] = 4.0;
    options.parameters["hand_close_s"] = kCloseS;
    options.parameters["watchdog_s"] = 0.2;
    sim_ = static_cast<SimulationComponent*>(
        &runtime_.AddComponent(std::make_unique<SimulationComponent>(options)));
    ASSERT_TRUE(runtime_.ConfigureAll()) << sim_->error_message();
    ASSERT_TRUE(command_.WaitForReaders(1, 5s));
    ASSERT_TRUE(hand_command_.WaitForReaders(1, 5s));
    ASSERT_TRUE(runtime_.ActivateAll());
  }
  void TearDown() override { runtime_.ShutdownAll(); }

  /// The box's position in the right TCP frame, read on the executor thread (the simulator is
  /// stepped there).
  Eigen::Vector3d BoxInTcp() {
    std::atomic<bool> done{false};
    Eigen::Vector3d p;
    sim_->Post([&] {
      Simulator& s = *sim_->simulator();
      p = s.TrueLinkPose("tcp_right").inverse() * s.SceneBodyPose("box").translation();
      done = true;
    });
    EXPECT_TRUE(WaitFor([&] { return done.load(); }));
    return p;
  }

  /// Drains the readers into the latest hand state per eef, the box's z and the sim time.
  void Poll() {
    hand_state_.Take([&](const ambidex_msgs_HandState& m) {
      Hand h;
      h.t = std::chrono::duration<double>(msgs::FromTime(m.header.stamp)).count();
      h.closed = m.closed;
      h.object = msgs::View(m.grasped_object);
      h.id = m.last_command_id;
      hands_[std::string(msgs::View(m.eef))] = h;
      ++hand_samples_;
    });
    objects_.Take([&](const ambidex_msgs_ObjectList& list) {
      if (list.objects._length == 1) box_z_ = list.objects._buffer[0].pose.position[2];
      sim_time_ = std::chrono::duration<double>(msgs::FromTime(list.header.stamp)).count();
    });
  }

  void SendHand(const std::string& eef, ambidex_msgs_HandAction action, std::uint64_t id) {
    msgs::Sample<ambidex_msgs_HandCommand> cmd;
    msgs::SetString(cmd->eef, eef);
    cmd->action = action;
    cmd->id = id;
    hand_command_.Publish(*cmd);
  }

  /// Streams a velocity command for one joint for `sim_s` of simulation time.
  void Move(const std::string& joint, double velocity, double sim_s) {
    msgs::Sample<ambidex_msgs_JointVelocityCommand> cmd;
    msgs::Assign(cmd->names, std::vector<std::string>{joint});
    msgs::Assign(cmd->velocity, std::vector<double>{velocity});
    Poll();
    const double end = sim_time_ + sim_s;
    ASSERT_TRUE(WaitFor([&] {
      command_.Publish(*cmd);
      std::this_thread::sleep_for(2ms);
      Poll();
      return sim_time_ >= end;
    }));
  }

  transport::DomainLease lease_ = transport::DomainLease::Acquire();
  component::Runtime runtime_{{.domain_id = lease_.id()}};
  SimulationComponent* sim_ = nullptr;
  transport::Publisher<ambidex_msgs_JointVelocityCommand> command_{
      runtime_.participant(), "robot/joint_velocity_command", Qos::Reliable(10)};
  transport::Publisher<ambidex_msgs_HandCommand> hand_command_{
      runtime_.participant(), "robot/hand_command", Qos::Reliable(10)};
  transport::Subscriber<ambidex_msgs_HandState> hand_state_{
      runtime_.participant(), "robot/hand_state",
      Qos{component::Reliability::kReliable, component::Durability::kTransientLocal, 8}};
  transport::Subscriber<ambidex_msgs_ObjectList> objects_{runtime_.participant(),
                                                          "sim/true_objects", Qos::Reliable(10)};
  std::map<std::string, Hand> hands_;
  int hand_samples_ = 0;
  double box_z_ = std::nan("");
  double sim_time_ = 0.0;
};

TEST_F(HandSystemTest, ClosedNextToTheBoxGraspsItAndLiftingTheArmRaisesIt) {
  // Both hands are announced open, holding nothing.
  ASSERT_TRUE(WaitFor([&] {
    Poll();
    return hands_.count("left") && hands_.count("right") && !std::isnan(box_z_);
  }));
  EXPECT_FALSE(hands_["right"].closed);
  EXPECT_EQ(hands_["right"].object, "");
  const double z0 = box_z_;

  SendHand("right", ambidex_msgs_HAND_CLOSE, 7);
  // Accepted at once (id 7, still open), closed and holding the box after hand_close_s.
  std::optional<double> accepted_at;
  ASSERT_TRUE(WaitFor([&] {
    Poll();
    const Hand& h = hands_["right"];
    if (h.id == 7 && !h.closed && !accepted_at) accepted_at = h.t;
    return h.id == 7 && h.closed;
  }));
  ASSERT_TRUE(accepted_at.has_value()) << "no HandState while the hand was closing";
  EXPECT_EQ(hands_["right"].object, "box");
  EXPECT_NEAR(hands_["right"].t - *accepted_at, kCloseS, 0.02);
  const Eigen::Vector3d held = BoxInTcp();
  EXPECT_LT(held.norm(), 0.06) << "the box touches the hand";

  // Lift the arm: shoulder_1_right < 0 raises the right TCP (about 7 cm for 0.2 rad at q = 0).
  Move("shoulder_1_right", -0.4, 0.6);
  Move("shoulder_1_right", 0.0, 0.3);
  Poll();
  EXPECT_GT(box_z_, z0 + 0.05) << "the box did not rise with the hand";
  EXPECT_LT((BoxInTcp() - held).norm(), 1e-9) << "the box keeps its place in the hand";

  // HAND_OPEN releases it where it is.
  SendHand("right", ambidex_msgs_HAND_OPEN, 8);
  ASSERT_TRUE(WaitFor([&] {
    Poll();
    return hands_["right"].id == 8;
  }));
  EXPECT_FALSE(hands_["right"].closed);
  EXPECT_EQ(hands_["right"].object, "");
  const double released_z = box_z_;
  Move("shoulder_1_right", 0.4, 0.3);
  Poll();
  EXPECT_NEAR(box_z_, released_z, 1e-9) << "a released box stays where it was";
}

TEST_F(HandSystemTest, CloseFarFromAnyObjectClosesOnNothing) {
  SendHand("left", ambidex_msgs_HAND_CLOSE, 3);
  ASSERT_TRUE(WaitFor([&] {
    Poll();
    return hands_["left"].id == 3 && hands_["left"].closed;
  }));
  EXPECT_EQ(hands_["left"].object, "");
  EXPECT_EQ(sim_->state(), component::State::kActive);
}

TEST_F(HandSystemTest, UnknownEndEffectorIsRejectedAndChangesNothing) {
  ASSERT_TRUE(WaitFor([&] {
    Poll();
    return hands_.count("left") && hands_.count("right");
  }));
  SendHand("nose", ambidex_msgs_HAND_CLOSE, 11);
  SendHand("right", ambidex_msgs_HAND_CLOSE, 12);  // a marker: arrives after "nose"
  ASSERT_TRUE(WaitFor([&] {
    Poll();
    return hands_["right"].id == 12 && hands_["right"].closed;
  }));
  EXPECT_EQ(hands_.count("nose"), 0u) << "a HandState for an unknown end effector";
  EXPECT_EQ(hands_["left"].id, 0u);
  EXPECT_FALSE(hands_["left"].closed);
  EXPECT_EQ(sim_->state(), component::State::kActive);
}

TEST_F(HandSystemTest, LateReaderGetsTheLatestStateOfEveryHand) {
  SendHand("right", ambidex_msgs_HAND_CLOSE, 5);
  ASSERT_TRUE(WaitFor([&] {
    Poll();
    return hands_["right"].closed;
  }));
  // Transient-local: a reader created now still learns both hands' states.
  transport::Subscriber<ambidex_msgs_HandState> late(
      runtime_.participant(), "robot/hand_state",
      Qos{component::Reliability::kReliable, component::Durability::kTransientLocal, 8});
  std::map<std::string, bool> closed;
  ASSERT_TRUE(WaitFor(
      [&] {
        late.Take([&](const ambidex_msgs_HandState& m) {
          closed[std::string(msgs::View(m.eef))] = m.closed;
        });
        return closed.size() == 2;
      },
      3s));
  EXPECT_TRUE(closed["right"]);
  EXPECT_FALSE(closed["left"]);
}

}  // namespace
}  // namespace ambidex::simulation
