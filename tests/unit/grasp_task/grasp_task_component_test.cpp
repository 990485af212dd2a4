// grasp_task::GraspTask on DDS (loopback, its own domain) with the test as every peer: a scene,
// a plan result for the plan request, SUCCEEDED statuses and a hand that takes the target. The
// component must send each command with the right fields (a lift path without visual correction
// that starts at the believed joints) and publish its phases on task/status.
#include "components/grasp_task/component/grasp_task_component.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/transport/participant.hpp"
#include "framework/runtime/transport/publisher.hpp"
#include "framework/runtime/transport/subscriber.hpp"

namespace ambidex::grasp_task {
namespace {

using namespace std::chrono_literals;
using component::Qos;

const std::vector<std::string> kArm = {"shoulder_1_left", "shoulder_2_left", "upperarm_left",
                                       "elbow_left",      "underarm_left",   "wrist_1_left",
                                       "wrist_2_left"};
const std::vector<double> kBent = {-0.6, -0.3, 0.2, -1.0, 0.1, 0.05, 0.1};

class GraspTaskComponentTest : public ::testing::Test {
 protected:
  void Start(std::map<std::string, component::ParamValue> extra = {}) {
    runtime_.emplace(component::RuntimeOptions{.domain_id = lease_.id()});
    component::ComponentOptions options;
    options.name = "task";
    options.runtime = &*runtime_;
    options.parameters["scene"] = AMBIDEX_SOURCE_DIR "/scenes/kitchen.yaml";
    options.parameters["tick_s"] = 0.01;
    options.parameters["seed"] = std::int64_t{9};
    // The fake peers answer no head path: no search and no look (their logic has unit tests).
    options.parameters["search_after_s"] = 0.0;
    options.parameters["look_min_error"] = 0.0;
    for (auto& [k, v] : extra)
      options.parameters[k] = v;
    task_ = &runtime_->AddComponent(std::make_unique<GraspTaskComponent>(options));
    transport::Participant& p = runtime_->participant();
    status_.emplace(p, "task/status", Qos::Latched(10));
    plan_requests_.emplace(p, "planning/plan_request", Qos::Reliable(10));
    executes_.emplace(p, "execution/request", Qos::Reliable(10));
    hands_.emplace(p, "robot/hand_command", Qos::Reliable(10));
    scene_.emplace(p, "perception/scene", Qos::Latched(1));
    plan_results_.emplace(p, "planning/plan_result", Qos::Latched(10));
    exec_status_.emplace(p, "execution/status", Qos::Reliable(10));
    hand_state_.emplace(p, "robot/hand_state", Qos::Reliable(10));
    joint_state_.emplace(p, "robot/joint_state", Qos::Reliable(10));
    ASSERT_TRUE(runtime_->ConfigureAll()) << task_->error_message();
    ASSERT_TRUE(runtime_->ActivateAll());
    ASSERT_TRUE(joint_state_->WaitForReaders(1, 5s));
    ASSERT_TRUE(scene_->WaitForReaders(1, 5s));
  }
  void TearDown() override {
    if (runtime_) runtime_->ShutdownAll();
  }

  void PublishJointState() {
    msgs::Sample<ambidex_msgs_JointState> m;
    msgs::Assign(m->names, kArm);
    msgs::Assign(m->position, kBent);
    joint_state_->Publish(*m);
  }
  void PublishScene() {
    msgs::Sample<ambidex_msgs_Scene> m;
    msgs::SetString(m->target.name, "mashed_potatoes");
    scene_->Publish(*m);
  }
  /// Waits for one sample on `reader`, copied by `copy`.
  template <class T, class F>
  bool WaitFor(transport::Subscriber<T>& reader, F&& copy, std::chrono::milliseconds timeout = 5s) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    bool got = false;
    while (!got && std::chrono::steady_clock::now() < deadline) {
      reader.Take(
          [&](const T& m) {
            if (!got) copy(m);
            got = true;
          },
          1);
      std::this_thread::sleep_for(1ms);
    }
    return got;
  }
  /// Waits until task/status reports `state` with a message that contains `text`; returns that
  /// message. (One Take may deliver several statuses: each is matched on its own.)
  std::optional<std::string> WaitState(const std::string& state,
                                       std::chrono::milliseconds timeout = 5s,
                                       const std::string& text = "") {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::optional<std::string> found;
    while (!found && std::chrono::steady_clock::now() < deadline) {
      status_->Take([&](const ambidex_msgs_ComponentStatus& m) {
        states_.emplace_back(msgs::View(m.state));
        const std::string message(msgs::View(m.message));
        if (!found && msgs::View(m.state) == state && message.find(text) != std::string::npos)
          found = message;
      });
      std::this_thread::sleep_for(1ms);
    }
    return found;
  }

  transport::DomainLease lease_ = transport::DomainLease::Acquire();
  std::optional<component::Runtime> runtime_;
  component::Component* task_ = nullptr;
  std::vector<std::string> states_;
  std::optional<transport::Subscriber<ambidex_msgs_ComponentStatus>> status_;
  std::optional<transport::Subscriber<ambidex_msgs_PlanRequest>> plan_requests_;
  std::optional<transport::Subscriber<ambidex_msgs_ExecuteRequest>> executes_;
  std::optional<transport::Subscriber<ambidex_msgs_HandCommand>> hands_;
  std::optional<transport::Publisher<ambidex_msgs_Scene>> scene_;
  std::optional<transport::Publisher<ambidex_msgs_PlanResult>> plan_results_;
  std::optional<transport::Publisher<ambidex_msgs_ExecutionStatus>> exec_status_;
  std::optional<transport::Publisher<ambidex_msgs_HandState>> hand_state_;
  std::optional<transport::Publisher<ambidex_msgs_JointState>> joint_state_;
};

TEST_F(GraspTaskComponentTest, DrivesTheWholeSequenceOverDds) {
  Start();
  ASSERT_TRUE(WaitState("waiting_for_scene"));
  PublishJointState();
  PublishScene();

  std::uint64_t plan_id = 0;
  std::string plan_eef;
  std::uint64_t seed = 0;
  int mode = -1;
  ASSERT_TRUE(WaitFor(*plan_requests_, [&](const ambidex_msgs_PlanRequest& m) {
    plan_id = m.id;
    plan_eef = msgs::View(m.eef);
    seed = m.seed;
    mode = static_cast<int>(m.mode);
  }));
  EXPECT_EQ(plan_eef, "any");
  EXPECT_EQ(seed, 9u);
  EXPECT_EQ(mode, static_cast<int>(ambidex_msgs_PLAN_GRASP));
  ASSERT_TRUE(WaitState("planning"));

  {  // The plan: two waypoints of the left arm, ending at the bent arm.
    msgs::Sample<ambidex_msgs_PlanResult> r;
    r->id = plan_id;
    r->success = true;
    msgs::SetString(r->eef, "left");
    msgs::SetString(r->grasp, "l_side_30");
    msgs::Assign(r->path.names, kArm);
    std::vector<double> w(kArm.size(), 0.0);
    w.insert(w.end(), kBent.begin(), kBent.end());
    r->path.waypoint_count = 2;
    msgs::Assign(r->path.waypoints, w);
    r->timings.planning_ms = 4.5;
    plan_results_->Publish(*r);
  }
  std::uint64_t approach_id = 0;
  bool approach_vc = false;
  std::uint32_t approach_waypoints = 0;
  std::string approach_grasp;
  ASSERT_TRUE(WaitFor(*executes_, [&](const ambidex_msgs_ExecuteRequest& m) {
    approach_id = m.id;
    approach_vc = m.visual_correction;
    approach_waypoints = m.path.waypoint_count;
    approach_grasp = msgs::View(m.grasp);
  }));
  EXPECT_TRUE(approach_vc);
  EXPECT_EQ(approach_waypoints, 2u);
  EXPECT_EQ(approach_grasp, "l_side_30");
  ASSERT_TRUE(WaitState("approaching"));

  msgs::Sample<ambidex_msgs_ExecutionStatus> st;
  st->id = approach_id;
  st->state = ambidex_msgs_EXEC_SUCCEEDED;
  st->progress = 1.0;
  exec_status_->Publish(*st);
  std::uint64_t hand_id = 0;
  std::string hand_eef;
  int action = -1;
  ASSERT_TRUE(WaitFor(*hands_, [&](const ambidex_msgs_HandCommand& m) {
    hand_id = m.id;
    hand_eef = msgs::View(m.eef);
    action = static_cast<int>(m.action);
  }));
  EXPECT_EQ(hand_eef, "left");
  EXPECT_EQ(action, static_cast<int>(ambidex_msgs_HAND_CLOSE));

  msgs::Sample<ambidex_msgs_HandState> hs;
  msgs::SetString(hs->eef, "left");
  hs->closed = true;
  msgs::SetString(hs->grasped_object, "mashed_potatoes");
  hs->last_command_id = hand_id;
  hand_state_->Publish(*hs);

  std::uint64_t lift_id = 0;
  bool lift_vc = true;
  std::vector<double> lift;
  std::vector<std::string> lift_names;
  ASSERT_TRUE(WaitFor(*executes_, [&](const ambidex_msgs_ExecuteRequest& m) {
    lift_id = m.id;
    lift_vc = m.visual_correction;
    const auto w = msgs::View(m.path.waypoints);
    lift.assign(w.begin(), w.end());
    lift_names = msgs::ToStrings(m.path.names);
  }));
  EXPECT_FALSE(lift_vc);
  EXPECT_EQ(lift_names, kArm);
  ASSERT_EQ(lift.size(), kArm.size() * 6) << "start + 5 lift steps";
  for (std::size_t j = 0; j < kArm.size(); ++j)
    EXPECT_NEAR(lift[j], kBent[j], 1e-12) << "the lift starts at the believed joints";
  EXPECT_NE(lift_id, approach_id);

  st->id = lift_id;
  exec_status_->Publish(*st);
  const auto done = WaitState("succeeded");
  ASSERT_TRUE(done) << "states seen: " << states_.size();
  EXPECT_NE(done->find("l_side_30"), std::string::npos) << *done;
}

TEST_F(GraspTaskComponentTest, PlanFailureIsPublishedAsFailed) {
  Start({{"eef", std::string("right")}, {"plan_attempts", std::int64_t{1}}});
  PublishScene();
  std::uint64_t plan_id = 0;
  std::string eef;
  ASSERT_TRUE(WaitFor(*plan_requests_, [&](const ambidex_msgs_PlanRequest& m) {
    plan_id = m.id;
    eef = msgs::View(m.eef);
  }));
  EXPECT_EQ(eef, "right");
  msgs::Sample<ambidex_msgs_PlanResult> r;
  r->id = plan_id;
  r->success = false;
  msgs::SetString(r->reason, "no_ik_solution");
  plan_results_->Publish(*r);
  const auto failed = WaitState("failed");
  ASSERT_TRUE(failed);
  EXPECT_EQ(*failed, "plan failed: no_ik_solution");
}

TEST_F(GraspTaskComponentTest, AFailedPlanIsRequestedAgainOnFreshAveragedScenesWithTheNextSeed) {
  Start({{"plan_attempts", std::int64_t{2}}, {"retry_scene_frames", std::int64_t{3}}});
  PublishScene();
  std::uint64_t plan_id = 0, seed = 0;
  std::uint32_t frames = 0;
  ASSERT_TRUE(WaitFor(*plan_requests_, [&](const ambidex_msgs_PlanRequest& m) {
    plan_id = m.id;
    seed = m.seed;
    frames = m.scene_frames;
  }));
  EXPECT_EQ(seed, 9u);
  EXPECT_EQ(frames, 1u);
  msgs::Sample<ambidex_msgs_PlanResult> r;
  r->id = plan_id;
  r->success = false;
  msgs::SetString(r->reason, "no_ik_solution");
  plan_results_->Publish(*r);
  // The start's own waiting_for_scene status may still be queued: wait for the retry's.
  const std::optional<std::string> waiting = WaitState("waiting_for_scene", 30s, "retry");
  ASSERT_TRUE(waiting);
  EXPECT_NE(waiting->find("retry 1 of 1"), std::string::npos) << *waiting;
  EXPECT_NE(waiting->find("averaging 3 scenes"), std::string::npos) << *waiting;
  // A scene every 100 ms until the retry comes: it needs three fresh ones (however slowly the
  // task takes them), and asks the planner to average three.
  int published = 0;
  bool requested = false;
  for (; !requested && published < 300; ++published) {
    PublishScene();
    requested = WaitFor(
        *plan_requests_,
        [&](const ambidex_msgs_PlanRequest& m) {
          EXPECT_GT(m.id, plan_id);
          seed = m.seed;
          frames = m.scene_frames;
        },
        100ms);
  }
  ASSERT_TRUE(requested);
  EXPECT_GE(published, 3);
  EXPECT_EQ(seed, 10u);
  EXPECT_EQ(frames, 3u);
}

TEST_F(GraspTaskComponentTest, MissingSceneParameterFailsToConfigure) {
  runtime_.emplace(component::RuntimeOptions{.domain_id = lease_.id()});
  component::ComponentOptions options;
  options.name = "task";
  options.runtime = &*runtime_;
  task_ = &runtime_->AddComponent(std::make_unique<GraspTaskComponent>(options));
  EXPECT_FALSE(runtime_->ConfigureAll());
  EXPECT_EQ(task_->state(), component::State::kUnconfigured);
}

}  // namespace
}  // namespace ambidex::grasp_task
