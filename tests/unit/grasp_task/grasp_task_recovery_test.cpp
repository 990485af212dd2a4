// The grasp task's recovery from an approach that stalls or stops on a collision force, driven
// with fake messages and fake time: which stops are recovered, the back-off path (the executed
// part of the approach reversed, without visual correction or compliance), the wait for fresh
// scenes, the re-plan without the failed grasp (the other hand first, then the remaining grasps
// of the failed hand, the most different approach first), the bound on the attempts and the
// summary's record of each attempt with its cause.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "components/grasp_task/grasp_task.hpp"
#include "components/grasp_task/recovery.hpp"
#include "framework/common/error.hpp"

namespace ambidex::grasp_task {
namespace {

using std::chrono::nanoseconds;

struct Recorder final : GraspTaskOutputs {
  std::vector<PlanCommand> plans;
  std::vector<ExecuteCommand> executes;
  std::vector<std::uint64_t> execute_cancels;
  std::vector<HandCloseCommand> hands;
  std::vector<TaskSummary> statuses;
  void SendPlanRequest(const PlanCommand& c) override { plans.push_back(c); }
  void SendPlanCancel(std::uint64_t) override {}
  void SendExecute(const ExecuteCommand& c) override { executes.push_back(c); }
  void SendExecuteCancel(std::uint64_t id) override { execute_cancels.push_back(id); }
  void SendHandClose(const HandCloseCommand& c) override { hands.push_back(c); }
  void PublishStatus(const TaskSummary& s) override { statuses.push_back(s); }
};

const std::vector<std::string> kJoints = {"j1", "j2"};
const std::string kStall = "stalled: joint j2 is blocked 51.0 mrad from its goal";

/// Left: l_front and its roll l_front_roll (same TCP side), l_side (90 deg away), l_top (45 deg);
/// right: r_front.
std::vector<EefGrasps> Grasps() {
  return {{"left",
           {{"l_front", {-0.05, 0, 0}},
            {"l_front_roll", {-0.05, 0, 0}},
            {"l_side", {0, 0.05, 0}},
            {"l_top", {-0.05, 0, 0.05}}}},
          {"right", {{"r_front", {-0.05, 0, 0}}}}};
}

nanoseconds T(double s) {
  return nanoseconds(static_cast<std::int64_t>(s * 1e9));
}

class RecoveryTest : public ::testing::Test {
 protected:
  RecoveryTest() { Make(GraspTaskParams{}); }

  void Make(GraspTaskParams p) {
    task_ = std::make_unique<GraspTask>(
        p, out_,
        [](const LiftQuery&, LiftPath& path, std::string&) {
          path.waypoints = {0.5, 0.5, 0.5, 0.6};
          return true;
        },
        AimFunction{},
        [this](const std::vector<std::string>& joints, std::vector<double>& q) {
          if (joints != kJoints) return false;
          q = current_;
          return true;
        });
  }
  /// Start, scene with grasps, peers: the first plan request ("any") is out.
  void ToPlanning() {
    task_->Start(T(0));
    task_->SetGrasps(Grasps());
    task_->OnScene("box", T(0.1));
    task_->SetPeersReady(true, T(0.2));
    ASSERT_EQ(task_->phase(), TaskPhase::kPlanning);
  }
  PlanReply Plan(const std::string& eef, const std::string& grasp) const {
    PlanReply r;
    r.id = task_->plan_id();
    r.success = true;
    r.eef = eef;
    r.grasp = grasp;
    r.joints = kJoints;
    r.waypoints = {0, 0, 0.2, 0.3, 0.5, 0.5, 0.6, 0.7};
    return r;
  }
  PlanReply NoPlan() const {
    PlanReply r;
    r.id = task_->plan_id();
    r.reason = "no_ik_solution";
    return r;
  }
  ExecReply Exec(ExecState s, double progress, std::string reason = "",
                 std::uint32_t segment = 0) const {
    return ExecReply{task_->execute_id(), s, std::move(reason), progress, segment};
  }
  /// The approach of (eef, grasp) runs to segment 2 and stalls there.
  void ApproachStalls(const std::string& eef, const std::string& grasp, double t) {
    task_->OnPlanResult(Plan(eef, grasp), T(t));
    ASSERT_EQ(task_->phase(), TaskPhase::kApproaching);
    task_->OnExecutionStatus(Exec(ExecState::kRunning, 0.5, "", 1), T(t + 1));
    task_->OnExecutionStatus(Exec(ExecState::kRunning, 0.7, "", 2), T(t + 2));
    task_->OnExecutionStatus(Exec(ExecState::kFailed, 0.7, kStall, 2), T(t + 3));
  }
  /// The back-off succeeds and `scenes` scenes come.
  void BackOff(double t, int scenes = 3) {
    ASSERT_EQ(task_->phase(), TaskPhase::kBackingOff);
    task_->OnExecutionStatus(Exec(ExecState::kSucceeded, 1.0), T(t - 1));  // the retreat
    ASSERT_EQ(task_->phase(), TaskPhase::kBackingOff);
    task_->OnExecutionStatus(Exec(ExecState::kSucceeded, 1.0), T(t));  // the way back
    for (int i = 0; i < scenes; ++i)
      task_->OnScene("box", T(t + 0.1 * (i + 1)));
  }

  Recorder out_;
  std::vector<double> current_ = {0.52, 0.55};
  std::unique_ptr<GraspTask> task_;
};

TEST(RecoveryRulesTest, OnlyStallsAndCollisionStopsAreRecovered) {
  EXPECT_EQ(ClassifyApproachStop(false, kStall), StopCause::kStall);
  EXPECT_EQ(ClassifyApproachStop(false, "stalled: no progress for 5.0 s; joint j1 is 3 mrad"),
            StopCause::kStall);
  EXPECT_EQ(ClassifyApproachStop(true, "collision force (filtered |F| 131.2 N)"),
            StopCause::kCollisionStop);
  EXPECT_EQ(ClassifyApproachStop(true, "collision force"), StopCause::kCollisionStop);
  EXPECT_FALSE(ClassifyApproachStop(true, "cancelled"));
  EXPECT_FALSE(ClassifyApproachStop(false, "sensor stream lost"));
  EXPECT_FALSE(ClassifyApproachStop(false, "rejected path: waypoint 1 is outside the limits"));
  EXPECT_FALSE(ClassifyApproachStop(true, kStall)) << "a stall is FAILED, not STOPPED";
  EXPECT_STREQ(ToString(StopCause::kStall), "stall");
  EXPECT_STREQ(ToString(StopCause::kCollisionStop), "collision_stop");
}

TEST(RecoveryRulesTest, TheOtherHandFirstThenTheMostDifferentGraspsOfTheFailedHand) {
  const std::vector<GraspChoice> failed = {{"left", "l_front"}};
  const std::vector<GraspChoice> expected = {
      {"right", ""}, {"left", "l_side"}, {"left", "l_top"}, {"left", "l_front_roll"}};
  EXPECT_EQ(RecoveryChoices(Grasps(), failed, "any"), expected);
  // One hand only: its remaining grasps.
  EXPECT_EQ(
      RecoveryChoices(Grasps(), failed, "left"),
      (std::vector<GraspChoice>{{"left", "l_side"}, {"left", "l_top"}, {"left", "l_front_roll"}}));
  // Both hands failed once: every remaining grasp on its own.
  EXPECT_EQ(
      RecoveryChoices(Grasps(), {{"left", "l_front"}, {"right", "r_front"}}, "any"),
      (std::vector<GraspChoice>{{"left", "l_side"}, {"left", "l_top"}, {"left", "l_front_roll"}}));
  // Nothing left.
  EXPECT_TRUE(RecoveryChoices(Grasps(), {{"right", "r_front"}}, "right").empty());
  // Without grasp lists: the planner's own choice.
  EXPECT_EQ(RecoveryChoices({}, failed, "any"), (std::vector<GraspChoice>{{"any", ""}}));
}

TEST(RecoveryRulesTest, TheBackOffRetreatsToTheLastWaypointPassedThenRetracesThePath) {
  const std::vector<double> w = {0, 0, 0.2, 0.3, 0.5, 0.5, 0.6, 0.7};
  Backoff b = MakeBackoff({0.52, 0.55}, w, 2, 2);
  EXPECT_EQ(b.retreat, (std::vector<double>{0.52, 0.55, 0.5, 0.5}));
  EXPECT_EQ(b.back, (std::vector<double>{0.5, 0.5, 0.2, 0.3, 0, 0}));
  b = MakeBackoff({0.5, 0.5}, w, 2, 2);
  EXPECT_EQ(b.retreat, (std::vector<double>{0.5, 0.5})) << "the current configuration once";
  b = MakeBackoff({}, w, 2, 1);
  EXPECT_EQ(b.retreat, (std::vector<double>{0.2, 0.3}));
  EXPECT_EQ(b.back, (std::vector<double>{0.2, 0.3, 0, 0}));
  b = MakeBackoff({}, w, 2, 9);
  EXPECT_EQ(b.retreat, (std::vector<double>{0.6, 0.7})) << "a segment past the end: the last";
  EXPECT_EQ(b.back, (std::vector<double>{0.6, 0.7, 0.5, 0.5, 0.2, 0.3, 0, 0}));
  b = MakeBackoff({0.1, 0.1}, w, 2, 0);
  EXPECT_EQ(b.back, (std::vector<double>{0, 0})) << "still a request of its own";
}

TEST_F(RecoveryTest, AStalledApproachBacksOffAndIsReplannedWithTheOtherHand) {
  ToPlanning();
  ApproachStalls("left", "l_front", 1.0);
  ASSERT_EQ(task_->phase(), TaskPhase::kBackingOff);
  ASSERT_EQ(out_.executes.size(), 2u);
  const ExecuteCommand retreat = out_.executes[1];
  EXPECT_EQ(retreat.eef, "left");
  EXPECT_EQ(retreat.grasp, "");
  EXPECT_EQ(retreat.joints, kJoints);
  EXPECT_EQ(retreat.waypoints, (std::vector<double>{0.52, 0.55, 0.5, 0.5}));
  EXPECT_FALSE(retreat.visual_correction);
  EXPECT_FALSE(retreat.compliance);
  ASSERT_EQ(task_->summary().recoveries.size(), 1u);
  const RecoveryRecord& r = task_->summary().recoveries[0];
  EXPECT_EQ(r.cause, StopCause::kStall);
  EXPECT_EQ(r.detail, kStall);
  EXPECT_EQ(r.eef, "left");
  EXPECT_EQ(r.grasp, "l_front");
  EXPECT_DOUBLE_EQ(r.progress, 0.7);
  EXPECT_EQ(task_->summary().message.rfind("recovery 1 of 2: stall of eef left grasp l_front", 0),
            0u)
      << task_->summary().message;

  // The way back is a request of its own, after the retreat.
  task_->OnScene("box", T(5.0));
  task_->OnExecutionStatus({retreat.id + 1, ExecState::kSucceeded, "", 1.0}, T(5.5));
  EXPECT_EQ(out_.executes.size(), 2u) << "a status of another id";
  task_->OnExecutionStatus(Exec(ExecState::kSucceeded, 1.0), T(6.0));
  ASSERT_EQ(task_->phase(), TaskPhase::kBackingOff);
  ASSERT_EQ(out_.executes.size(), 3u);
  const ExecuteCommand back = out_.executes[2];
  EXPECT_NE(back.id, retreat.id);
  EXPECT_EQ(back.waypoints, (std::vector<double>{0.5, 0.5, 0.2, 0.3, 0, 0}));
  EXPECT_EQ(back.joints, kJoints);
  EXPECT_FALSE(back.visual_correction);
  EXPECT_FALSE(back.compliance);
  EXPECT_EQ(out_.plans.size(), 1u) << "no plan while backing off";

  // Re-perceive: no plan before recovery_scenes fresh scenes.
  task_->OnExecutionStatus(Exec(ExecState::kSucceeded, 1.0), T(8.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kWaitingForScene);
  task_->OnScene("box", T(8.1));
  task_->OnScene("box", T(8.2));
  EXPECT_EQ(out_.plans.size(), 1u);
  task_->OnScene("box", T(8.3));
  ASSERT_EQ(out_.plans.size(), 2u);
  EXPECT_EQ(out_.plans[1].eef, "right");
  EXPECT_EQ(out_.plans[1].grasp, "");
  EXPECT_NE(out_.plans[1].seed, out_.plans[0].seed);
  EXPECT_EQ(out_.plans[1].scene_frames, 1) << "the latest scene, not an average";

  task_->OnPlanResult(Plan("right", "r_front"), T(8.5));
  ASSERT_EQ(task_->phase(), TaskPhase::kApproaching);
  EXPECT_EQ(out_.executes.back().grasp, "r_front");
  EXPECT_TRUE(out_.executes.back().visual_correction);
  EXPECT_EQ(task_->summary().recoveries[0].outcome.rfind("re-planned: eef right grasp r_front", 0),
            0u);
  task_->OnExecutionStatus(Exec(ExecState::kSucceeded, 1.0), T(12.0));
  ASSERT_EQ(task_->phase(), TaskPhase::kClosing);
  EXPECT_EQ(out_.hands.back().eef, "right");
  task_->OnHandState({"right", true, "box", task_->hand_id()}, T(12.5));
  task_->OnExecutionStatus(Exec(ExecState::kSucceeded, 1.0), T(14.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kSucceeded);
  EXPECT_EQ(task_->summary().grasp, "r_front");
  EXPECT_EQ(task_->summary().recoveries.size(), 1u);
}

TEST_F(RecoveryTest, ACollisionStopIsReplannedGraspByGraspWhenTheOtherHandDoesNotPlan) {
  ToPlanning();
  task_->OnPlanResult(Plan("left", "l_front"), T(1.0));
  task_->OnExecutionStatus(
      Exec(ExecState::kStopped, 0.4, "collision force (filtered |F| 131.0 N)", 1), T(3.0));
  ASSERT_EQ(task_->phase(), TaskPhase::kBackingOff);
  EXPECT_EQ(out_.executes.back().waypoints, (std::vector<double>{0.52, 0.55, 0.2, 0.3}));
  EXPECT_EQ(task_->summary().recoveries[0].cause, StopCause::kCollisionStop);
  EXPECT_EQ(task_->summary().recoveries[0].detail, "collision force (filtered |F| 131.0 N)");
  BackOff(6.0);
  ASSERT_EQ(out_.plans.size(), 2u);
  EXPECT_EQ(out_.plans[1].eef, "right");
  task_->OnPlanResult(NoPlan(), T(6.5));
  ASSERT_EQ(out_.plans.size(), 3u) << "the next choice at once, on the same scene";
  EXPECT_EQ(out_.plans[2].eef, "left");
  EXPECT_EQ(out_.plans[2].grasp, "l_side");
  task_->OnPlanResult(NoPlan(), T(6.6));
  ASSERT_EQ(out_.plans.size(), 4u);
  EXPECT_EQ(out_.plans[3].grasp, "l_top");
  task_->OnPlanResult(Plan("left", "l_top"), T(6.7));
  EXPECT_EQ(task_->phase(), TaskPhase::kApproaching);
  EXPECT_EQ(task_->summary().grasp, "l_top");
}

TEST_F(RecoveryTest, TheAttemptsAreBoundedAndTheFailureKeepsTheCause) {
  GraspTaskParams p;
  p.recovery_attempts = 1;
  Make(p);
  ToPlanning();
  ApproachStalls("left", "l_front", 1.0);
  BackOff(8.0);
  ApproachStalls("right", "r_front", 9.0);
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(out_.executes.size(), 4u) << "approach, retreat, way back, approach: no more";
  EXPECT_EQ(task_->summary().failure,
            "approach failed: " + kStall + " (after 1 recovery attempts)");
  EXPECT_EQ(task_->summary().recoveries.size(), 1u);
}

TEST_F(RecoveryTest, NoGraspLeftToPlanFailsWithTheStopsCause) {
  ToPlanning();
  ApproachStalls("left", "l_front", 1.0);
  BackOff(8.0);
  for (int i = 0; i < 4; ++i)  // right, l_side, l_top, l_front_roll
    task_->OnPlanResult(NoPlan(), T(9.0 + i));
  EXPECT_EQ(out_.plans.size(), 5u);
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  const std::string& f = task_->summary().failure;
  EXPECT_EQ(f.rfind("approach failed: " + kStall, 0), 0u) << f;
  EXPECT_NE(f.find("no other grasp could be planned (4 tried)"), std::string::npos) << f;
  EXPECT_EQ(task_->summary().recoveries[0].outcome, "no other grasp could be planned (4 tried)");
}

TEST_F(RecoveryTest, AFailedBackOffFailsTheTask) {
  ToPlanning();
  ApproachStalls("left", "l_front", 1.0);
  task_->OnExecutionStatus(Exec(ExecState::kStopped, 0.1, "cancelled"), T(5.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(task_->summary().failure,
            "approach failed: " + kStall + " (recovery 1: back-off stopped: cancelled)");
}

TEST_F(RecoveryTest, ABackOffTimeoutCancelsIt) {
  ToPlanning();
  ApproachStalls("left", "l_front", 1.0);
  const std::uint64_t back = task_->execute_id();
  task_->Tick(T(4.0 + 29.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kBackingOff);
  task_->Tick(T(4.0 + 31.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(out_.execute_cancels, std::vector<std::uint64_t>{back});
  EXPECT_EQ(task_->summary().failure, "approach failed: " + kStall +
                                          " (recovery 1: timeout: backing_off took longer than "
                                          "30 s)");
}

TEST_F(RecoveryTest, OtherStopsAndLiftStallsAreNotRecovered) {
  ToPlanning();
  task_->OnPlanResult(Plan("left", "l_front"), T(1.0));
  task_->OnExecutionStatus(Exec(ExecState::kFailed, 0.4, "sensor stream lost"), T(2.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_TRUE(task_->summary().recoveries.empty());

  ToPlanning();
  task_->OnPlanResult(Plan("left", "l_front"), T(1.0));
  task_->OnExecutionStatus(Exec(ExecState::kSucceeded, 1.0), T(3.0));
  task_->OnHandState({"left", true, "box", task_->hand_id()}, T(3.5));
  ASSERT_EQ(task_->phase(), TaskPhase::kLifting);
  task_->OnExecutionStatus(Exec(ExecState::kFailed, 0.4, kStall), T(4.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(task_->summary().failure, "lift failed: " + kStall);
  EXPECT_TRUE(task_->summary().recoveries.empty());
}

TEST_F(RecoveryTest, ThePlannerChoosingTheFailedGraspAgainIsNotExecuted) {
  ToPlanning();
  task_->SetGrasps({});  // no grasp lists: the one choice is the planner's
  ApproachStalls("left", "l_front", 1.0);
  BackOff(8.0);
  ASSERT_EQ(out_.plans.size(), 2u);
  EXPECT_EQ(out_.plans[1].eef, "any");
  task_->OnPlanResult(Plan("left", "l_front"), T(9.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(out_.executes.size(), 3u) << "approach and back-off only";
}

TEST_F(RecoveryTest, RestartForgetsTheFailedGrasps) {
  ToPlanning();
  ApproachStalls("left", "l_front", 1.0);
  ToPlanning();
  EXPECT_TRUE(task_->summary().recoveries.empty());
  EXPECT_EQ(out_.plans.back().eef, "any");
  EXPECT_EQ(out_.plans.back().grasp, "");
}

TEST(RecoveryLookTest, AfterTheBackOffTheHeadLooksAtTheTargetAgainBeforeTheReplan) {
  Recorder out;
  int aims = 0;
  GraspTask task(
      GraspTaskParams{}, out,
      [](const LiftQuery&, LiftPath& path, std::string&) {
        path.waypoints = {0.5, 0.5};
        return true;
      },
      [&](const Eigen::Vector3d&, std::vector<double>& head, double& error) {
        ++aims;
        head = {-0.5, 0, 0.1, -0.5};
        error = aims == 1 ? 0.05 : 0.6;  // centred at the start, far off after the back-off
        return true;
      });
  const Eigen::Vector3d target(0.6, 0, 1.0);
  task.Start(T(0));
  task.OnHeadPosition({-0.4, 0, 0, -0.4});
  task.SetGrasps(Grasps());
  task.OnScene("box", T(0.1), target);
  task.SetPeersReady(true, T(0.2));
  ASSERT_EQ(task.phase(), TaskPhase::kPlanning) << "no look: the target was centred";
  PlanReply plan;
  plan.id = task.plan_id();
  plan.success = true;
  plan.eef = "left";
  plan.grasp = "l_front";
  plan.joints = kJoints;
  plan.waypoints = {0, 0, 0.2, 0.3};
  task.OnPlanResult(plan, T(1.0));
  task.OnExecutionStatus({task.execute_id(), ExecState::kFailed, kStall, 0.6, 1}, T(3.0));
  ASSERT_EQ(task.phase(), TaskPhase::kBackingOff);
  task.OnExecutionStatus({task.execute_id(), ExecState::kSucceeded, "", 1.0}, T(4.0));
  task.OnExecutionStatus({task.execute_id(), ExecState::kSucceeded, "", 1.0}, T(5.0));
  ASSERT_EQ(task.phase(), TaskPhase::kLooking);
  const ExecuteCommand& look = out.executes.back();
  EXPECT_EQ(look.eef, "head");
  EXPECT_EQ(look.waypoints, (std::vector<double>{-0.4, 0, 0, -0.4, -0.5, 0, 0.1, -0.5}));
  for (int i = 0; i < 3; ++i)
    task.OnScene("box", T(5.1 + 0.1 * i), target);
  EXPECT_EQ(out.plans.size(), 1u) << "scenes during the look do not count";
  task.OnExecutionStatus({look.id, ExecState::kSucceeded, "", 1.0}, T(6.0));
  for (int i = 0; i < 3; ++i)
    task.OnScene("box", T(6.1 + 0.1 * i), target);
  ASSERT_EQ(out.plans.size(), 2u);
  EXPECT_EQ(out.plans[1].eef, "right");
}

TEST_F(RecoveryTest, ATargetNotPerceivedAgainFailsWithTheStopsCause) {
  GraspTaskParams p;
  p.search_after_s = 0.0;  // no search: the scene timeout ends the wait
  Make(p);
  ToPlanning();
  ApproachStalls("left", "l_front", 1.0);
  BackOff(6.0, /*scenes=*/0);
  ASSERT_EQ(task_->phase(), TaskPhase::kWaitingForScene);
  task_->Tick(T(6.0 + 31.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(task_->summary().failure,
            "approach failed: " + kStall +
                " (recovery 1: not perceived again within 30 s (no scene came))");
  EXPECT_EQ(out_.plans.size(), 1u);
}

TEST(RecoveryParamsTest, OutOfRangeValuesNameTheField) {
  Recorder out;
  const auto lift = [](const LiftQuery&, LiftPath&, std::string&) { return true; };
  const auto expect_error = [&](GraspTaskParams p, const std::string& field) {
    try {
      GraspTask t(p, out, lift);
      ADD_FAILURE() << "expected InputError for " << field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  GraspTaskParams p;
  p.recovery_attempts = -1;
  expect_error(p, "recovery_attempts");
  p.recovery_attempts = 21;
  expect_error(p, "recovery_attempts");
  p = GraspTaskParams{};
  p.recovery_scenes = 0;
  expect_error(p, "recovery_scenes");
  p = GraspTaskParams{};
  p.backoff_timeout_s = 0.0;
  expect_error(p, "backoff_timeout_s");
  for (const int frames : {0, 31}) {
    p = GraspTaskParams{};
    p.retry_scene_frames = frames;
    expect_error(p, "retry_scene_frames");
  }
  p = GraspTaskParams{};
  p.recovery_attempts = 0;
  EXPECT_NO_THROW(GraspTask(p, out, lift));
}

}  // namespace
}  // namespace ambidex::grasp_task
