// planning::MotionPlanning on DDS (loopback, its own domain per test): plan requests in, results
// out, cancellation through the cancel topic, malformed requests answered with a named field.
#include "components/motion_planning/component/motion_planning_component.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <thread>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "framework/conversions/scene_message.hpp"
#include "framework/msgs/pose_conversion.hpp"
#include "framework/robotics/scene/scene_loader.hpp"
#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/transport/publisher.hpp"
#include "framework/runtime/transport/subscriber.hpp"

namespace ambidex::planning {
namespace {

using namespace std::chrono_literals;
using component::Qos;

std::string Scene(const char* name) {
  return std::string(AMBIDEX_SOURCE_DIR "/scenes/") + name;
}

struct Result {
  std::uint64_t id = 0;
  bool success = false;
  std::string reason, eef, grasp;
  std::vector<std::string> names;
  std::uint32_t waypoint_count = 0;
  std::vector<double> waypoints;
  double planning_ms = 0, smoothing_ms = 0, total_ms = 0;
  std::optional<Eigen::Isometry3d> target;  ///< PlanResult.target when has_target
};

class MotionPlanningComponentTest : public ::testing::Test {
 protected:
  /// Starts a runtime with the component on `scene` and the test's publishers/subscriber.
  void Start(const std::string& scene, std::int64_t ik_attempts = 100,
             bool refuse_unreachable = true) {
    runtime_.emplace(component::RuntimeOptions{.domain_id = lease_.id()});
    component::ComponentOptions options;
    options.name = "planner";
    options.runtime = &*runtime_;
    options.parameters["scene"] = scene;
    options.parameters["ik_attempts"] = ik_attempts;
    options.parameters["refuse_unreachable"] = refuse_unreachable;
    options.parameters["threads"] = std::int64_t{1};
    planner_ = static_cast<MotionPlanningComponent*>(
        &runtime_->AddComponent(std::make_unique<MotionPlanningComponent>(options)));
    ASSERT_TRUE(runtime_->ConfigureAll()) << planner_->error_message();
    transport::Participant& p = runtime_->participant();
    results_.emplace(p, "planning/plan_result", Qos::Latched(10));
    requests_.emplace(p, "planning/plan_request", Qos::Reliable(10));
    cancels_.emplace(p, "planning/plan_cancel", Qos::Reliable(10));
    scenes_.emplace(p, "perception/scene", Qos::Latched(1));
    joints_.emplace(p, "robot/joint_state", Qos::Reliable(10));
    ASSERT_TRUE(requests_->WaitForReaders(1, 5s));
    ASSERT_TRUE(cancels_->WaitForReaders(1, 5s));
    ASSERT_TRUE(scenes_->WaitForReaders(1, 5s));
    ASSERT_TRUE(joints_->WaitForReaders(1, 5s));
    ASSERT_TRUE(runtime_->ActivateAll());
  }
  void TearDown() override {
    if (runtime_) runtime_->ShutdownAll();
  }

  void Send(std::uint64_t id, const std::string& eef, double timeout_s = 5.0,
            const std::string& grasp = "", std::uint32_t scene_frames = 0) {
    msgs::Sample<ambidex_msgs_PlanRequest> r;
    r->scene_frames = scene_frames;
    r->id = id;
    r->mode = ambidex_msgs_PLAN_GRASP;
    msgs::SetString(r->eef, eef);
    msgs::SetString(r->grasp, grasp);
    r->timeout_s = timeout_s;
    r->seed = 7;
    requests_->Publish(*r);
  }

  /// Waits for the result with this id.
  std::optional<Result> WaitResult(std::uint64_t id, std::chrono::milliseconds timeout = 10s) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      std::optional<Result> found;
      results_->Take([&](const ambidex_msgs_PlanResult& m) {
        Result r;
        r.id = m.id;
        r.success = m.success;
        r.reason = msgs::View(m.reason);
        r.eef = msgs::View(m.eef);
        r.grasp = msgs::View(m.grasp);
        r.names = msgs::ToStrings(m.path.names);
        r.waypoint_count = m.path.waypoint_count;
        r.waypoints.assign(msgs::View(m.path.waypoints).begin(),
                           msgs::View(m.path.waypoints).end());
        r.planning_ms = m.timings.planning_ms;
        r.smoothing_ms = m.timings.smoothing_ms;
        r.total_ms = m.timings.total_ms;
        if (m.has_target) r.target = msgs::ToIsometry(m.target);
        if (r.id == id) found = r;
      });
      if (found) return found;
      std::this_thread::sleep_for(1ms);
    }
    return std::nullopt;
  }

  transport::DomainLease lease_ = transport::DomainLease::Acquire();
  std::optional<component::Runtime> runtime_;
  MotionPlanningComponent* planner_ = nullptr;
  std::optional<transport::Subscriber<ambidex_msgs_PlanResult>> results_;
  std::optional<transport::Publisher<ambidex_msgs_PlanRequest>> requests_;
  std::optional<transport::Publisher<ambidex_msgs_PlanCancel>> cancels_;
  std::optional<transport::Publisher<ambidex_msgs_Scene>> scenes_;
  std::optional<transport::Publisher<ambidex_msgs_JointState>> joints_;

  /// Publishes `scene` as perception would (poses in the robot's base frame) and waits until
  /// the planner accepted `expected_total` scenes.
  void PublishScene(const scene::Scene& scene, std::uint64_t expected_total) {
    msgs::Sample<ambidex_msgs_Scene> m;
    conversions::ToSceneMessage(scene, "base_link", std::chrono::nanoseconds(0), *m);
    scenes_->Publish(*m);
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (planner_->scenes_received() < expected_total &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(1ms);
    ASSERT_EQ(planner_->scenes_received(), expected_total);
  }

  /// Waits until the planner's executor has handled every sample written before the call (not
  /// a fixed time: a loaded executor may be late by any amount). A closure posted after the
  /// write may run in an executor iteration that had already passed its readers, so it posts a
  /// second one: that runs after the next wait, which sees the sample (read conditions are
  /// level-triggered), and after that iteration's reader dispatch.
  void Flush() {
    auto done = std::make_shared<std::atomic<bool>>(false);
    planner_->Post([this, done] { planner_->Post([done] { *done = true; }); });
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (!*done && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(1ms);
    ASSERT_TRUE(*done) << "the planner's executor never ran the posted closures";
  }

  /// Publishes a robot/joint_state and waits until the planner has taken it.
  void PublishJoints(const std::vector<std::string>& names, const std::vector<double>& positions) {
    msgs::Sample<ambidex_msgs_JointState> m;
    msgs::Assign(m->names, names);
    msgs::Assign(m->position, positions);
    joints_->Publish(*m);
    Flush();
  }

  /// A PLAN_JOINTS request of the left arm to elbow_left = 0.3 with an optional start.
  std::optional<Result> PlanJoints(std::uint64_t id, const std::vector<std::string>& start_names,
                                   const std::vector<double>& start_positions) {
    msgs::Sample<ambidex_msgs_PlanRequest> j;
    j->id = id;
    j->mode = ambidex_msgs_PLAN_JOINTS;
    msgs::SetString(j->eef, "left");
    msgs::SetString(j->grasp, "");
    msgs::Assign(j->goal_names, std::vector<std::string>{"elbow_left"});
    msgs::Assign(j->goal_positions, std::vector<double>{0.3});
    msgs::Assign(j->start_names, start_names);
    msgs::Assign(j->start_positions, start_positions);
    j->timeout_s = 5.0;
    j->seed = 3;
    requests_->Publish(*j);
    return WaitResult(id);
  }
};

/// The value of joint `name` in the first waypoint of a result.
double StartOf(const Result& r, const std::string& name) {
  for (std::size_t j = 0; j < r.names.size(); ++j) {
    if (r.names[j] == name) return r.waypoints[j];
  }
  ADD_FAILURE() << name << " is not a planned joint";
  return std::nan("");
}

TEST_F(MotionPlanningComponentTest, KitchenRequestReturnsAPathFromTheSceneStart) {
  ASSERT_NO_FATAL_FAILURE(Start(Scene("kitchen.yaml")));
  Send(11, "left");
  const std::optional<Result> r = WaitResult(11);
  ASSERT_TRUE(r.has_value()) << "no result";
  ASSERT_TRUE(r->success) << r->reason;
  EXPECT_EQ(r->reason, "");
  EXPECT_EQ(r->eef, "left");
  EXPECT_FALSE(r->grasp.empty());

  // The planned joints and the start are those of the scene's left-arm problem.
  GraspProblemParams params;
  params.eef = "left";
  const GraspPlanningProblem problem(Scene("kitchen.yaml"), params);
  const EefSetup setup = problem.MakeSetup("left");
  EXPECT_EQ(r->names, setup.task.chain->joint_names());
  ASSERT_GE(r->waypoint_count, 2u);
  ASSERT_EQ(r->waypoints.size(), r->waypoint_count * r->names.size());
  for (std::size_t j = 0; j < r->names.size(); ++j)
    EXPECT_NEAR(r->waypoints[j], setup.task.start[j], 1e-9) << r->names[j];
  // The path moves somewhere: its end differs from the start.
  double moved = 0.0;
  const std::size_t last = (r->waypoint_count - 1) * r->names.size();
  for (std::size_t j = 0; j < r->names.size(); ++j)
    moved += std::abs(r->waypoints[last + j] - r->waypoints[j]);
  EXPECT_GT(moved, 0.05);
  EXPECT_GT(r->planning_ms, 0.0);
  EXPECT_GE(r->total_ms, r->planning_ms + r->smoothing_ms);
  // The result names the target pose it was planned for, in base_link.
  ASSERT_TRUE(r->target.has_value());
  const scene::Scene& s = problem.scene();
  EXPECT_TRUE(r->target->isApprox(s.robot_pose.inverse() * s.target().shape.pose, 1e-9));
}

TEST_F(MotionPlanningComponentTest, UnreachableSceneFailsWithNoIkSolutionOrTimeout) {
  ASSERT_NO_FATAL_FAILURE(Start(Scene("kitchen_unreachable.yaml")));
  Send(5, "any", 2.0);
  const std::optional<Result> r = WaitResult(5);
  ASSERT_TRUE(r.has_value()) << "no result";
  EXPECT_FALSE(r->success);
  // Every grasp lies beyond the arms' reach, and the reason says so without any IK.
  EXPECT_EQ(r->reason, "no_ik_solution (grasps refused: 20 beyond reach)");
  EXPECT_EQ(r->waypoint_count, 0u);
}

TEST_F(MotionPlanningComponentTest, CancelTopicStopsALongRequestQuickly) {
  // A huge IK budget and timeout, and IK for every grasp: unreachable grasps keep the planner
  // busy until cancelled.
  ASSERT_NO_FATAL_FAILURE(Start(Scene("kitchen_unreachable.yaml"), 100'000'000, false));
  Send(42, "any", 120.0);
  ASSERT_TRUE([&] {
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (!planner_->busy() && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(1ms);
    return planner_->busy();
  }()) << "the request never started";
  std::this_thread::sleep_for(200ms);
  ASSERT_TRUE(planner_->busy()) << "the long request ended by itself";

  // A second request while busy is rejected, and the executor answers it while planning runs.
  Send(43, "any", 1.0);
  const std::optional<Result> busy = WaitResult(43, 30s);
  ASSERT_TRUE(busy.has_value());
  EXPECT_FALSE(busy->success);
  EXPECT_EQ(busy->reason, "busy");

  // A cancel for another id is ignored; the matching one stops the planner.
  ambidex_msgs_PlanCancel other{99};
  cancels_->Publish(other);
  ASSERT_NO_FATAL_FAILURE(Flush());
  EXPECT_TRUE(planner_->busy());
  const auto t0 = std::chrono::steady_clock::now();
  ambidex_msgs_PlanCancel cancel{42};
  cancels_->Publish(cancel);
  // Any bound well below the request's 120 s timeout tells a cancel from a timeout; how fast it
  // is on a loaded machine is not asserted (printed only).
  const std::optional<Result> r = WaitResult(42, 30s);
  const auto latency = std::chrono::steady_clock::now() - t0;
  ASSERT_TRUE(r.has_value()) << "no result after cancel";
  EXPECT_FALSE(r->success);
  EXPECT_EQ(r->reason, "cancelled");
  std::cout << "cancel latency " << std::chrono::duration<double, std::milli>(latency).count()
            << " ms\n";
  EXPECT_FALSE(planner_->busy());

  // The component accepts the next request afterwards.
  Send(44, "bogus");
  const std::optional<Result> next = WaitResult(44);
  ASSERT_TRUE(next.has_value());
  EXPECT_NE(next->reason, "busy");
}

TEST_F(MotionPlanningComponentTest, MalformedRequestsGetAFailureNamingTheField) {
  ASSERT_NO_FATAL_FAILURE(Start(Scene("kitchen.yaml")));
  Send(1, "middle");
  std::optional<Result> r = WaitResult(1);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->success);
  EXPECT_NE(r->reason.find("eef"), std::string::npos) << r->reason;
  EXPECT_NE(r->reason.find("middle"), std::string::npos) << r->reason;

  Send(2, "left", 5.0, "no_such_grasp");
  r = WaitResult(2);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->success);
  EXPECT_NE(r->reason.find("grasp"), std::string::npos) << r->reason;

  Send(3, "left", std::numeric_limits<double>::quiet_NaN());
  r = WaitResult(3);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->success);
  EXPECT_NE(r->reason.find("timeout_s"), std::string::npos) << r->reason;

  // A finite timeout beyond what the clock can hold (it overflowed the deadline's ticks).
  Send(31, "left", 1e300);
  r = WaitResult(31);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->success);
  EXPECT_NE(r->reason.find("timeout_s"), std::string::npos) << r->reason;

  // PLAN_JOINTS with a NaN goal value, then with an unknown joint.
  msgs::Sample<ambidex_msgs_PlanRequest> j;
  j->id = 4;
  j->mode = ambidex_msgs_PLAN_JOINTS;
  msgs::SetString(j->eef, "left");
  msgs::SetString(j->grasp, "");
  msgs::Assign(j->goal_names, std::vector<std::string>{"elbow_left"});
  msgs::Assign(j->goal_positions, std::vector<double>{std::nan("")});
  j->timeout_s = 1.0;
  requests_->Publish(*j);
  r = WaitResult(4);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->success);
  EXPECT_NE(r->reason.find("goal_positions"), std::string::npos) << r->reason;
  EXPECT_NE(r->reason.find("elbow_left"), std::string::npos) << r->reason;

  j->id = 5;
  msgs::Assign(j->goal_names, std::vector<std::string>{"no_such_joint"});
  msgs::Assign(j->goal_positions, std::vector<double>{0.1});
  requests_->Publish(*j);
  r = WaitResult(5);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->success);
  EXPECT_NE(r->reason.find("goal_names"), std::string::npos) << r->reason;

  // (An out-of-range mode cannot be sent: Cyclone rejects it at the writer; the component
  // still checks it.)

  // The component is still alive and plans a good exact-goal request.
  EXPECT_EQ(planner_->state(), component::State::kActive);
  j->id = 7;
  j->mode = ambidex_msgs_PLAN_JOINTS;
  msgs::Assign(j->goal_names, std::vector<std::string>{"elbow_left"});
  msgs::Assign(j->goal_positions, std::vector<double>{0.3});
  requests_->Publish(*j);
  r = WaitResult(7);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->success) << r->reason;
}

TEST_F(MotionPlanningComponentTest, LateSubscriberStillGetsTheResult) {
  ASSERT_NO_FATAL_FAILURE(Start(Scene("kitchen.yaml")));
  Send(21, "right");
  ASSERT_TRUE(WaitResult(21).has_value());
  transport::Subscriber<ambidex_msgs_PlanResult> late(runtime_->participant(),
                                                      "planning/plan_result", Qos::Latched(10));
  bool got = false;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (!got && std::chrono::steady_clock::now() < deadline) {
    late.Take([&](const ambidex_msgs_PlanResult& m) { got = got || m.id == 21; });
    std::this_thread::sleep_for(1ms);
  }
  EXPECT_TRUE(got) << "transient-local result not delivered to a late reader";
}

TEST_F(MotionPlanningComponentTest, EmptySceneParameterFailsConfigure) {
  component::Runtime runtime({.domain_id = lease_.id()});
  component::ComponentOptions options;
  options.name = "planner";
  options.runtime = &runtime;
  runtime.AddComponent(std::make_unique<MotionPlanningComponent>(options));
  EXPECT_FALSE(runtime.ConfigureAll());
}

TEST_F(MotionPlanningComponentTest, PerceivedSceneReplacesTheFilesObstaclesTargetAndGrasps) {
  ASSERT_NO_FATAL_FAILURE(Start(Scene("kitchen.yaml")));
  // The perceived scene: the same kitchen, but only left grasps, under other names.
  scene::Scene perceived = scene::LoadScene(Scene("kitchen.yaml"));
  scene::Object& target = perceived.objects[perceived.target_index];
  std::erase_if(target.grasps, [](const scene::GraspSet& s) { return s.end_effector != "left"; });
  for (scene::Grasp& g : target.grasps[0].grasps)
    g.name = "seen_" + g.name;
  ASSERT_NO_FATAL_FAILURE(PublishScene(perceived, 1));

  Send(31, "left", 5.0, "l_side_30");  // a grasp of the file, not of the perceived target
  std::optional<Result> r = WaitResult(31);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->success);
  EXPECT_NE(r->reason.find("invalid grasp"), std::string::npos) << r->reason;
  Send(32, "right");  // the perceived target has no right-hand grasps
  r = WaitResult(32);
  ASSERT_TRUE(r.has_value());
  EXPECT_NE(r->reason.find("invalid eef"), std::string::npos) << r->reason;
  Send(33, "any");
  r = WaitResult(33);
  ASSERT_TRUE(r.has_value());
  ASSERT_TRUE(r->success) << r->reason;
  EXPECT_EQ(r->eef, "left");
  EXPECT_EQ(r->grasp.rfind("seen_", 0), 0u) << r->grasp;

  // A malformed scene is ignored; the previous perceived scene stays.
  msgs::Sample<ambidex_msgs_Scene> bad;
  conversions::ToSceneMessage(perceived, "base_link", std::chrono::nanoseconds(0), *bad);
  bad->target.pose.position[0] = std::nan("");
  scenes_->Publish(*bad);
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(planner_->scenes_received(), 1u);

  // The perceived target moved out of reach (where kitchen_unreachable has it): no plan.
  const scene::Scene far = scene::LoadScene(Scene("kitchen_unreachable.yaml"));
  target.shape.pose = far.target().shape.pose;
  ASSERT_NO_FATAL_FAILURE(PublishScene(perceived, 2));
  Send(34, "any", 2.0);
  r = WaitResult(34);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->success);
  EXPECT_EQ(r->reason.rfind("no_ik_solution (grasps refused: ", 0), 0u) << r->reason;
}

TEST_F(MotionPlanningComponentTest, SceneFramesPlansOnTheBodyPosesAveragedOverTheLastScenes) {
  // 29 perceived scenes with the target out of reach, then one with it where the kitchen has
  // it: the latest alone plans, the average of the last 30 (nearly the far pose) does not, and
  // more frames than are kept is a malformed request.
  ASSERT_NO_FATAL_FAILURE(Start(Scene("kitchen.yaml")));
  scene::Scene near = scene::LoadScene(Scene("kitchen.yaml"));
  scene::Scene far = near;
  far.objects[far.target_index].shape.pose =
      scene::LoadScene(Scene("kitchen_unreachable.yaml")).target().shape.pose;
  for (std::uint64_t k = 1; k <= 29; ++k)
    ASSERT_NO_FATAL_FAILURE(PublishScene(far, k));
  ASSERT_NO_FATAL_FAILURE(PublishScene(near, 30));
  Send(41, "any", 5.0, "", 1);
  std::optional<Result> r = WaitResult(41);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(r->success) << r->reason;
  ASSERT_TRUE(r->target.has_value());
  EXPECT_TRUE(r->target->translation().isApprox(
      near.robot_pose.inverse() * near.target().shape.pose.translation(), 1e-9));
  Send(42, "any", 2.0, "", 30);
  r = WaitResult(42);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->success);
  EXPECT_EQ(r->reason.rfind("no_ik_solution", 0), 0u) << r->reason;
  EXPECT_FALSE(r->target.has_value()) << "a failed plan names no target";
  Send(43, "any", 2.0, "", 31);
  r = WaitResult(43);
  ASSERT_TRUE(r.has_value());
  EXPECT_FALSE(r->success);
  EXPECT_NE(r->reason.find("invalid scene_frames"), std::string::npos) << r->reason;
}

TEST_F(MotionPlanningComponentTest, StartIsTheRequestsElseTheJointStateElseTheScenes) {
  ASSERT_NO_FATAL_FAILURE(Start(Scene("kitchen.yaml")));  // start {}: every joint at 0
  std::optional<Result> r = PlanJoints(41, {}, {});
  ASSERT_TRUE(r.has_value());
  ASSERT_TRUE(r->success) << r->reason;
  EXPECT_EQ(StartOf(*r, "elbow_left"), 0.0);

  // The robot's joint state (with a joint the robot does not have) becomes the start.
  PublishJoints({"elbow_left", "shoulder_1_left", "not_a_joint"}, {0.5, -0.2, 5.0});
  r = PlanJoints(42, {}, {});
  ASSERT_TRUE(r.has_value());
  ASSERT_TRUE(r->success) << r->reason;
  EXPECT_DOUBLE_EQ(StartOf(*r, "elbow_left"), 0.5);
  EXPECT_DOUBLE_EQ(StartOf(*r, "shoulder_1_left"), -0.2);
  EXPECT_DOUBLE_EQ(StartOf(*r, "wrist_1_left"), 0.0);  // not in the joint state: scene start

  // A start in the request wins; the joints it does not name keep the scene's start.
  r = PlanJoints(43, {"elbow_left"}, {0.6});
  ASSERT_TRUE(r.has_value());
  ASSERT_TRUE(r->success) << r->reason;
  EXPECT_DOUBLE_EQ(StartOf(*r, "elbow_left"), 0.6);
  EXPECT_DOUBLE_EQ(StartOf(*r, "shoulder_1_left"), 0.0);

  // An encoder reading just past a limit (an offset at the limit) is clamped into it.
  PublishJoints({"elbow_left"}, {0.9599 + 0.01});
  r = PlanJoints(44, {}, {});
  ASSERT_TRUE(r.has_value());
  ASSERT_TRUE(r->success) << r->reason;
  EXPECT_NEAR(StartOf(*r, "elbow_left"), 0.959931088597, 1e-9);
}

TEST_F(MotionPlanningComponentTest, InvalidStartsGetAnImmediateFailureNamingTheField) {
  ASSERT_NO_FATAL_FAILURE(Start(Scene("kitchen.yaml")));
  const auto reason = [&](std::uint64_t id, const std::vector<std::string>& names,
                          const std::vector<double>& positions) {
    const std::optional<Result> r = PlanJoints(id, names, positions);
    EXPECT_TRUE(r.has_value());
    EXPECT_FALSE(r && r->success);
    return r ? r->reason : std::string();
  };
  std::string why = reason(51, {"wrist_1_left", "elbow_left"}, {0.0, std::nan("")});
  EXPECT_NE(why.find("start_positions[1]"), std::string::npos) << why;
  EXPECT_NE(why.find("elbow_left"), std::string::npos) << why;
  why = reason(52, {"elbow_left"}, {2.0});
  EXPECT_NE(why.find("start_positions[0]"), std::string::npos) << why;
  EXPECT_NE(why.find("limits"), std::string::npos) << why;
  why = reason(53, {"knee_left"}, {0.0});
  EXPECT_NE(why.find("start_names[0]"), std::string::npos) << why;
  why = reason(54, {"elbow_left", "wrist_1_left"}, {0.1});
  EXPECT_NE(why.find("start_positions"), std::string::npos) << why;

  PublishJoints({"wrist_1_left", "elbow_left"}, {0.0, std::nan("")});
  why = reason(55, {}, {});
  EXPECT_NE(why.find("robot/joint_state.position[1]"), std::string::npos) << why;
  PublishJoints({"elbow_left"}, {1.5});  // beyond the 0.02 rad tolerance
  why = reason(56, {}, {});
  EXPECT_NE(why.find("robot/joint_state.position[0]"), std::string::npos) << why;
  EXPECT_NE(why.find("limits"), std::string::npos) << why;
  // Still alive: a good start plans.
  const std::optional<Result> ok = PlanJoints(57, {"elbow_left"}, {0.6});
  ASSERT_TRUE(ok.has_value());
  EXPECT_TRUE(ok->success) << ok->reason;
}

}  // namespace
}  // namespace ambidex::planning
