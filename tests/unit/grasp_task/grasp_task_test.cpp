// The grasp task's state machine driven with fake messages and fake time: the happy path, a
// failed plan, a failed or stopped execution, a hand that closes on nothing or on another object,
// a dropped object, timeouts of every phase, and messages of other requests ignored.
#include "components/grasp_task/grasp_task.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "framework/common/error.hpp"

namespace ambidex::grasp_task {
namespace {

using std::chrono::milliseconds;
using std::chrono::nanoseconds;
using std::chrono::seconds;

/// Records every command and status.
struct Recorder final : GraspTaskOutputs {
  std::vector<PlanCommand> plans;
  std::vector<std::uint64_t> plan_cancels;
  std::vector<ExecuteCommand> executes;
  std::vector<std::uint64_t> execute_cancels;
  std::vector<HandCloseCommand> hands;
  std::vector<TaskSummary> statuses;
  void SendPlanRequest(const PlanCommand& c) override { plans.push_back(c); }
  void SendPlanCancel(std::uint64_t id) override { plan_cancels.push_back(id); }
  void SendExecute(const ExecuteCommand& c) override { executes.push_back(c); }
  void SendExecuteCancel(std::uint64_t id) override { execute_cancels.push_back(id); }
  void SendHandClose(const HandCloseCommand& c) override { hands.push_back(c); }
  void PublishStatus(const TaskSummary& s) override { statuses.push_back(s); }
};

const std::vector<std::string> kJoints = {"j1", "j2"};

class GraspTaskTest : public ::testing::Test {
 protected:
  GraspTaskTest() { Make(GraspTaskParams{}); }

  void Make(GraspTaskParams params) {
    task_ = std::make_unique<GraspTask>(
        params, out_, [this](const LiftQuery& q, LiftPath& path, std::string& reason) {
          lift_queries_.push_back(q);
          if (!lift_ok_) {
            reason = "no IK solution 2.0 cm above the grasp";
            return false;
          }
          path.joints = lift_joints_;
          path.waypoints = lift_waypoints_;
          return true;
        });
  }

  nanoseconds T(double s) { return nanoseconds(static_cast<std::int64_t>(s * 1e9)); }

  /// Start, scene and peers: the plan request goes out.
  void ToPlanning() {
    task_->Start(T(0));
    task_->OnScene("box", T(0.1));
    task_->SetPeersReady(true, T(0.2));
    ASSERT_EQ(task_->phase(), TaskPhase::kPlanning);
  }
  PlanReply GoodPlan() const {
    PlanReply r;
    r.id = task_->plan_id();
    r.success = true;
    r.eef = "left";
    r.grasp = "l_side_30";
    r.joints = kJoints;
    r.waypoints = {0, 0, 0.2, 0.3, 0.5, 0.5};
    r.target = Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.1, 0.9));
    r.planning_ms = 12.5;
    r.smoothing_ms = 3.0;
    r.total_ms = 20.0;
    return r;
  }
  ExecReply Exec(ExecState s, double progress = 0.0, std::string reason = "") const {
    return ExecReply{task_->execute_id(), s, std::move(reason), progress};
  }
  HandReply Hand(bool closed, std::string object) const {
    return HandReply{"left", closed, std::move(object), task_->hand_id()};
  }
  void ToApproaching() {
    ToPlanning();
    task_->OnPlanResult(GoodPlan(), T(1.0));
    ASSERT_EQ(task_->phase(), TaskPhase::kApproaching);
  }
  void ToClosing() {
    ToApproaching();
    task_->OnExecutionStatus(Exec(ExecState::kSucceeded, 1.0), T(7.0));
    ASSERT_EQ(task_->phase(), TaskPhase::kClosing);
  }
  void ToLifting() {
    ToClosing();
    task_->OnHandState(Hand(true, "box"), T(7.5));
    ASSERT_EQ(task_->phase(), TaskPhase::kLifting);
  }

  std::vector<std::string> Phases() const {
    std::vector<std::string> out;
    for (const TaskSummary& s : out_.statuses) {
      if (out.empty() || out.back() != ToString(s.phase)) out.push_back(ToString(s.phase));
    }
    return out;
  }

  Recorder out_;
  bool lift_ok_ = true;
  std::vector<std::string> lift_joints_;  ///< empty: the lift is over the plan's joints
  std::vector<double> lift_waypoints_ = {0.5, 0.5, 0.5, 0.6, 0.5, 0.7};
  std::vector<LiftQuery> lift_queries_;
  std::unique_ptr<GraspTask> task_;
};

TEST_F(GraspTaskTest, HappyPathSendsEachCommandOnceAndSucceeds) {
  GraspTaskParams p;
  p.seed = 42;
  p.plan_timeout_s = 3.0;
  Make(p);
  task_->Start(T(0));
  EXPECT_EQ(task_->phase(), TaskPhase::kWaitingForScene);
  task_->OnScene("box", T(0.1));
  EXPECT_EQ(task_->phase(), TaskPhase::kWaitingForScene) << "no request before the peers match";
  EXPECT_TRUE(out_.plans.empty());
  task_->SetPeersReady(true, T(0.2));
  ASSERT_EQ(out_.plans.size(), 1u);
  EXPECT_EQ(out_.plans[0].eef, "any");
  EXPECT_EQ(out_.plans[0].seed, 42u);
  EXPECT_DOUBLE_EQ(out_.plans[0].timeout_s, 3.0);
  EXPECT_EQ(out_.plans[0].id, task_->plan_id());

  task_->OnPlanResult(GoodPlan(), T(1.0));
  ASSERT_EQ(out_.executes.size(), 1u);
  const ExecuteCommand approach = out_.executes[0];  // a copy: the lift is sent after it
  EXPECT_EQ(approach.eef, "left");
  EXPECT_EQ(approach.grasp, "l_side_30");
  EXPECT_EQ(approach.joints, kJoints);
  EXPECT_EQ(approach.waypoints, GoodPlan().waypoints);
  EXPECT_TRUE(approach.visual_correction);
  EXPECT_TRUE(approach.compliance);
  // The visual correction's virtual target is the pose the plan was made for.
  ASSERT_TRUE(approach.planned_target.has_value());
  EXPECT_TRUE(approach.planned_target->isApprox(*GoodPlan().target));
  EXPECT_NE(approach.id, task_->plan_id());

  task_->OnExecutionStatus(Exec(ExecState::kRunning, 0.5), T(4.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kApproaching);
  EXPECT_DOUBLE_EQ(task_->summary().progress, 0.5);
  task_->OnExecutionStatus(Exec(ExecState::kSucceeded, 1.0), T(7.0));
  ASSERT_EQ(out_.hands.size(), 1u);
  EXPECT_EQ(out_.hands[0].eef, "left");
  EXPECT_DOUBLE_EQ(task_->summary().approach_s, 6.0);

  task_->OnHandState(Hand(false, ""), T(7.2));  // still closing
  EXPECT_EQ(task_->phase(), TaskPhase::kClosing);
  task_->OnHandState(Hand(true, "box"), T(7.5));
  ASSERT_EQ(lift_queries_.size(), 1u);
  EXPECT_EQ(lift_queries_[0].eef, "left");
  EXPECT_EQ(lift_queries_[0].joints, kJoints);
  ASSERT_EQ(out_.executes.size(), 2u);
  const ExecuteCommand& lift = out_.executes[1];
  EXPECT_FALSE(lift.visual_correction) << "the lift runs without visual correction";
  EXPECT_EQ(lift.joints, kJoints);
  EXPECT_EQ(lift.waypoints.size(), 6u);
  EXPECT_NE(lift.id, approach.id);

  task_->OnExecutionStatus(Exec(ExecState::kSucceeded, 1.0), T(9.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kSucceeded);
  EXPECT_DOUBLE_EQ(task_->summary().lift_s, 1.5);
  EXPECT_EQ(task_->summary().eef, "left");
  EXPECT_EQ(task_->summary().grasp, "l_side_30");
  EXPECT_DOUBLE_EQ(task_->summary().planning_ms, 12.5);
  EXPECT_TRUE(task_->summary().failure.empty());
  EXPECT_EQ(Phases(), (std::vector<std::string>{"waiting_for_scene", "planning", "approaching",
                                                "closing", "lifting", "succeeded"}));
  EXPECT_NE(out_.statuses.back().message.find("l_side_30"), std::string::npos);
  // Nothing moves after the end, not even a timeout.
  task_->Tick(T(1000));
  EXPECT_EQ(task_->phase(), TaskPhase::kSucceeded);
}

TEST_F(GraspTaskTest, NoVisualCorrectionParameterReachesTheApproach) {
  GraspTaskParams p;
  p.visual_correction = false;
  p.eef = "right";
  Make(p);
  ToPlanning();
  EXPECT_EQ(out_.plans[0].eef, "right");
  task_->OnPlanResult(GoodPlan(), T(1.0));
  ASSERT_EQ(out_.executes.size(), 1u);
  EXPECT_FALSE(out_.executes[0].visual_correction);
}

TEST_F(GraspTaskTest, PlanFailureFailsWithThePlannersReason) {
  GraspTaskParams p;
  p.plan_attempts = 1;
  Make(p);
  ToPlanning();
  PlanReply r;
  r.id = task_->plan_id();
  r.success = false;
  r.reason = "no_ik_solution";
  task_->OnPlanResult(r, T(2.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(task_->summary().failure, "plan failed: no_ik_solution");
  EXPECT_TRUE(out_.executes.empty());
}

/// A failed plan is retried with another seed once retry_scene_frames fresh scenes have come,
/// on their average, each retry recorded; the last attempt's failure fails the task.
TEST_F(GraspTaskTest, AFailedPlanIsRetriedOnFreshAveragedScenesWithAnotherSeed) {
  ToPlanning();
  const std::uint64_t seed = out_.plans[0].seed;
  const int frames = GraspTaskParams{}.retry_scene_frames;
  ASSERT_GT(frames, 1);
  for (int attempt = 1; attempt <= 3; ++attempt) {
    ASSERT_EQ(out_.plans.size(), static_cast<std::size_t>(attempt));
    EXPECT_EQ(out_.plans.back().seed, seed + static_cast<std::uint64_t>(attempt - 1));
    EXPECT_EQ(out_.plans.back().scene_frames, attempt == 1 ? 1 : frames);
    PlanReply r;
    r.id = task_->plan_id();
    r.reason = attempt == 2 ? "timeout" : "no_ik_solution";
    task_->OnPlanResult(r, T(attempt));
    if (attempt == 3) break;
    EXPECT_EQ(task_->phase(), TaskPhase::kWaitingForScene);
    EXPECT_NE(task_->summary().message.find(fmt::format("retry {} of 2", attempt)),
              std::string::npos)
        << task_->summary().message;
    task_->Tick(T(attempt + 0.1));  // no new plan before the fresh scenes
    EXPECT_EQ(out_.plans.size(), static_cast<std::size_t>(attempt));
    for (int k = 1; k < frames; ++k)
      task_->OnScene("box", T(attempt + 0.2 + 0.01 * k));
    EXPECT_EQ(out_.plans.size(), static_cast<std::size_t>(attempt)) << "before the last scene";
    task_->OnScene("box", T(attempt + 0.5));
    EXPECT_EQ(task_->phase(), TaskPhase::kPlanning);
  }
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(task_->summary().failure, "plan failed: no_ik_solution");
  EXPECT_EQ(task_->summary().retries,
            (std::vector<std::string>{"planning: no_ik_solution", "planning: timeout"}));
}

TEST_F(GraspTaskTest, ARetriedPlanThatSucceedsIsExecuted) {
  ToPlanning();
  PlanReply r;
  r.id = task_->plan_id();
  r.reason = "no_ik_solution";
  task_->OnPlanResult(r, T(1));
  for (int k = 0; k < GraspTaskParams{}.retry_scene_frames; ++k)
    task_->OnScene("box", T(1.1 + 0.01 * k));
  task_->OnPlanResult(GoodPlan(), T(1.5));
  EXPECT_EQ(task_->phase(), TaskPhase::kApproaching);
  EXPECT_EQ(task_->summary().retries.size(), 1u);
}

TEST_F(GraspTaskTest, MalformedPlanFails) {
  ToPlanning();
  PlanReply r = GoodPlan();
  r.waypoints.pop_back();
  task_->OnPlanResult(r, T(2.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_NE(task_->summary().failure.find("malformed path"), std::string::npos);
}

TEST_F(GraspTaskTest, ResultsAndStatusesOfOtherRequestsAreIgnored) {
  ToPlanning();
  PlanReply other = GoodPlan();
  other.id = task_->plan_id() + 100;
  other.success = false;
  task_->OnPlanResult(other, T(1.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kPlanning);
  task_->OnPlanResult(GoodPlan(), T(1.0));
  ASSERT_EQ(task_->phase(), TaskPhase::kApproaching);
  // A late result of the same request, and statuses of another execution, change nothing.
  task_->OnPlanResult(GoodPlan(), T(1.5));
  EXPECT_EQ(out_.executes.size(), 1u);
  task_->OnExecutionStatus({task_->execute_id() + 7, ExecState::kSucceeded, "", 1.0}, T(2.0));
  task_->OnExecutionStatus({task_->execute_id() + 7, ExecState::kFailed, "x", 0.0}, T(2.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kApproaching);
  // A hand state of the other hand or of another command does not count.
  task_->OnExecutionStatus(Exec(ExecState::kSucceeded, 1.0), T(3.0));
  ASSERT_EQ(task_->phase(), TaskPhase::kClosing);
  task_->OnHandState({"right", true, "box", task_->hand_id()}, T(3.1));
  task_->OnHandState({"left", true, "box", task_->hand_id() + 1}, T(3.1));
  EXPECT_EQ(task_->phase(), TaskPhase::kClosing);
}

TEST_F(GraspTaskTest, ExecutionFailureFailsTheTask) {
  ToApproaching();
  task_->OnExecutionStatus(Exec(ExecState::kFailed, 0.3, "joint_state lost"), T(3.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(task_->summary().failure, "approach failed: joint_state lost");
  EXPECT_TRUE(out_.hands.empty());
}

TEST_F(GraspTaskTest, ExecutionStoppedByACollisionFailsTheTaskWithoutRecovery) {
  GraspTaskParams p;
  p.recovery_attempts = 0;
  Make(p);
  ToApproaching();
  task_->OnExecutionStatus(Exec(ExecState::kPaused, 0.4), T(3.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kApproaching) << "a pause is not a failure";
  task_->OnExecutionStatus(Exec(ExecState::kStopped, 0.4, "collision force"), T(3.5));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(task_->summary().failure, "approach stopped: collision force");
}

TEST_F(GraspTaskTest, HandClosedOnNothingIsGraspNotTaken) {
  ToClosing();
  task_->OnHandState(Hand(true, ""), T(7.1));
  EXPECT_EQ(task_->phase(), TaskPhase::kClosing) << "the attach may follow the closing";
  task_->Tick(T(7.3));
  EXPECT_EQ(task_->phase(), TaskPhase::kClosing);
  task_->Tick(T(7.7));  // settle time 0.5 s passed without a new hand state
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(task_->summary().failure, "grasp not taken: hand left closed on nothing");
  EXPECT_TRUE(lift_queries_.empty());
  EXPECT_EQ(out_.executes.size(), 1u);
}

TEST_F(GraspTaskTest, HandHoldingAnotherObjectIsGraspNotTaken) {
  ToClosing();
  task_->OnHandState(Hand(true, "cup"), T(7.1));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_NE(task_->summary().failure.find("holds 'cup', not the target 'box'"), std::string::npos);
}

TEST_F(GraspTaskTest, LiftWithoutIkSolutionFails) {
  lift_ok_ = false;
  ToClosing();
  task_->OnHandState(Hand(true, "box"), T(7.5));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(task_->summary().failure, "lift: no IK solution 2.0 cm above the grasp");
}

TEST_F(GraspTaskTest, LiftOverItsOwnChainIsExecutedOverThoseJoints) {
  lift_joints_ = {"hip", "j1", "j2"};  // e.g. the hip in front of the planned arm
  lift_waypoints_ = {0.0, 0.5, 0.5, 0.1, 0.5, 0.6};
  ToClosing();
  task_->OnHandState(Hand(true, "box"), T(7.5));
  ASSERT_EQ(task_->phase(), TaskPhase::kLifting);
  ASSERT_EQ(out_.executes.size(), 2u);
  EXPECT_EQ(out_.executes[1].joints, lift_joints_);
  EXPECT_EQ(out_.executes[1].waypoints, lift_waypoints_);
  EXPECT_NE(out_.statuses.back().message.find("with the hip"), std::string::npos);
}

TEST_F(GraspTaskTest, LiftPathNotMatchingItsJointsFails) {
  lift_joints_ = {"hip", "j1", "j2"};
  lift_waypoints_ = {0.0, 0.5, 0.5, 0.1};  // 4 values for 3 joints
  ToClosing();
  task_->OnHandState(Hand(true, "box"), T(7.5));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(task_->summary().failure, "lift: malformed lift path (4 values for 3 joints)");
  EXPECT_EQ(out_.executes.size(), 1u);
}

TEST_F(GraspTaskTest, DroppedObjectDuringTheLiftFailsAndCancels) {
  ToLifting();
  const std::uint64_t lift_id = task_->execute_id();
  task_->OnHandState(Hand(true, "box"), T(8.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kLifting);
  task_->OnHandState(Hand(true, ""), T(8.2));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(out_.execute_cancels, std::vector<std::uint64_t>{lift_id});
}

TEST_F(GraspTaskTest, LiftExecutionFailureFails) {
  ToLifting();
  task_->OnExecutionStatus(Exec(ExecState::kFailed, 0.0, "rejected: joint limits"), T(8.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(task_->summary().failure, "lift failed: rejected: joint limits");
}

TEST_F(GraspTaskTest, SceneTimeoutNamesWhatIsMissing) {
  task_->Start(T(0));
  task_->SetPeersReady(true, T(0));
  task_->Tick(T(29.9));
  EXPECT_EQ(task_->phase(), TaskPhase::kWaitingForScene);
  task_->Tick(T(30.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_NE(task_->summary().failure.find("timeout: waiting_for_scene"), std::string::npos);
  EXPECT_NE(task_->summary().failure.find("no perception/scene"), std::string::npos);
}

TEST_F(GraspTaskTest, PeersMissingTimeout) {
  task_->Start(T(0));
  task_->OnScene("box", T(0));
  task_->Tick(T(31));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_NE(task_->summary().failure.find("not found"), std::string::npos);
  EXPECT_TRUE(out_.plans.empty());
}

TEST_F(GraspTaskTest, PlanningTimeoutCancelsThePlan) {
  ToPlanning();
  task_->Tick(T(60.1));  // entered at t = 0.2: not yet
  EXPECT_EQ(task_->phase(), TaskPhase::kPlanning);
  task_->Tick(T(60.2));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(out_.plan_cancels, std::vector<std::uint64_t>{task_->plan_id()});
  EXPECT_NE(task_->summary().failure.find("timeout: planning"), std::string::npos);
}

TEST_F(GraspTaskTest, ApproachTimeoutCancelsTheExecution) {
  GraspTaskParams p;
  p.approach_timeout_s = 5.0;
  Make(p);
  ToApproaching();  // entered at t = 1
  task_->Tick(T(5.9));
  EXPECT_EQ(task_->phase(), TaskPhase::kApproaching);
  task_->Tick(T(6.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(out_.execute_cancels, std::vector<std::uint64_t>{task_->execute_id()});
}

TEST_F(GraspTaskTest, CloseTimeoutWhenTheHandNeverAnswers) {
  ToClosing();  // entered at t = 7
  task_->Tick(T(11.9));
  EXPECT_EQ(task_->phase(), TaskPhase::kClosing);
  task_->Tick(T(12.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_NE(task_->summary().failure.find("timeout: closing"), std::string::npos);
}

TEST_F(GraspTaskTest, LiftTimeoutCancelsTheLift) {
  ToLifting();  // entered at t = 7.5
  task_->Tick(T(37.5));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(out_.execute_cancels.size(), 1u);
  EXPECT_NE(task_->summary().failure.find("timeout: lifting"), std::string::npos);
}

TEST_F(GraspTaskTest, ProgressIsRepublishedInSteps) {
  ToApproaching();
  const std::size_t before = out_.statuses.size();
  for (int i = 1; i <= 100; ++i)
    task_->OnExecutionStatus(Exec(ExecState::kRunning, i / 100.0), T(1.0 + i * 0.01));
  const std::size_t published = out_.statuses.size() - before;
  EXPECT_GE(published, 9u);
  EXPECT_LE(published, 11u);
  EXPECT_NE(out_.statuses.back().message.find("%"), std::string::npos);
}

TEST_F(GraspTaskTest, RestartForgetsThePreviousRun) {
  ToApproaching();
  const std::uint64_t old_plan = task_->plan_id();
  task_->Start(T(50));
  EXPECT_EQ(task_->phase(), TaskPhase::kPlanning) << "scene and peers are still known";
  EXPECT_GT(task_->plan_id(), old_plan);
  EXPECT_TRUE(task_->summary().eef.empty());
}

/// No scene a second after the start: the head follows the search path from where it is.
TEST_F(GraspTaskTest, NoSceneStartsTheHeadsSearchFromTheCurrentHeadPose) {
  task_->Start(T(0));
  task_->SetPeersReady(true, T(0));
  const std::vector<double> head = {-0.1, 0.0, 0.2, 0.05};
  task_->OnHeadPosition(head);
  task_->Tick(T(0.9));
  EXPECT_EQ(task_->phase(), TaskPhase::kWaitingForScene);
  EXPECT_TRUE(out_.executes.empty());
  task_->Tick(T(1.0));
  ASSERT_EQ(task_->phase(), TaskPhase::kSearching);
  ASSERT_EQ(out_.executes.size(), 1u);
  const ExecuteCommand& c = out_.executes[0];
  const GraspTaskParams d;
  EXPECT_EQ(c.eef, "head");
  EXPECT_EQ(c.joints, d.search_joints);
  EXPECT_FALSE(c.visual_correction);
  EXPECT_FALSE(c.compliance);
  ASSERT_EQ(c.waypoints.size(), head.size() + d.search_poses.size());
  EXPECT_TRUE(std::equal(head.begin(), head.end(), c.waypoints.begin()));
  EXPECT_TRUE(std::equal(d.search_poses.begin(), d.search_poses.end(), c.waypoints.begin() + 4));
  task_->Tick(T(2.0));  // one search only
  EXPECT_EQ(out_.executes.size(), 1u);
}

TEST_F(GraspTaskTest, TheFirstSceneCancelsTheSearchAndThePlanGoesOut) {
  task_->Start(T(0));
  task_->SetPeersReady(true, T(0));
  task_->OnHeadPosition({0, 0, 0, 0});
  task_->Tick(T(1.0));
  ASSERT_EQ(task_->phase(), TaskPhase::kSearching);
  const std::uint64_t search = out_.executes[0].id;
  task_->OnScene("box", T(2.5));
  EXPECT_EQ(task_->phase(), TaskPhase::kPlanning);
  ASSERT_EQ(out_.execute_cancels.size(), 1u);
  EXPECT_EQ(out_.execute_cancels[0], search);
  ASSERT_EQ(out_.plans.size(), 1u);
  // The cancelled search's STOPPED status does not fail the task.
  task_->OnExecutionStatus(ExecReply{search, ExecState::kStopped, "cancelled", 0.4}, T(2.6));
  EXPECT_EQ(task_->phase(), TaskPhase::kPlanning);
  task_->OnPlanResult(GoodPlan(), T(3.0));
  EXPECT_EQ(task_->phase(), TaskPhase::kApproaching);
}

TEST_F(GraspTaskTest, ASearchThatEndsWithoutASceneFailsWithTargetNotSeen) {
  task_->Start(T(0));
  task_->SetPeersReady(true, T(0));
  task_->OnHeadPosition({0, 0, 0, 0});
  task_->Tick(T(1.0));
  const std::uint64_t search = out_.executes[0].id;
  task_->OnExecutionStatus(ExecReply{search + 7, ExecState::kSucceeded, "", 1.0}, T(5));
  EXPECT_EQ(task_->phase(), TaskPhase::kSearching);
  task_->OnExecutionStatus(ExecReply{search, ExecState::kSucceeded, "", 1.0}, T(6));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_NE(task_->summary().failure.find("target not seen"), std::string::npos);
  EXPECT_NE(task_->summary().failure.find("9 poses"), std::string::npos);
}

TEST_F(GraspTaskTest, ARejectedOrTimedOutSearchFailsAndSaysWhy) {
  task_->Start(T(0));
  task_->SetPeersReady(true, T(0));
  task_->OnHeadPosition({0, 0, 0, 0});
  task_->Tick(T(1.0));
  task_->OnExecutionStatus(ExecReply{out_.executes[0].id, ExecState::kFailed, "no head", 0},
                           T(1.1));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_NE(task_->summary().failure.find("target not seen: the head's search failed: no head"),
            std::string::npos)
      << task_->summary().failure;

  task_->Start(T(10));
  task_->OnHeadPosition({0, 0, 0, 0});
  task_->Tick(T(11));
  ASSERT_EQ(task_->phase(), TaskPhase::kSearching);
  task_->Tick(T(11 + GraspTaskParams{}.search_timeout_s));
  EXPECT_EQ(task_->phase(), TaskPhase::kFailed);
  EXPECT_EQ(out_.execute_cancels.back(), out_.executes.back().id);
  EXPECT_NE(task_->summary().failure.find("timeout: searching"), std::string::npos);
}

TEST_F(GraspTaskTest, NoSearchWithoutHeadJointsOrWhenSwitchedOff) {
  GraspTaskParams p;
  p.search_after_s = 0.0;
  Make(p);
  task_->Start(T(0));
  task_->SetPeersReady(true, T(0));
  task_->OnHeadPosition({0, 0, 0, 0});
  task_->Tick(T(5));
  EXPECT_EQ(task_->phase(), TaskPhase::kWaitingForScene);
  EXPECT_TRUE(out_.executes.empty());
}

/// A task whose aim function turns the head to (0.1, 0.2, 0.3, 0.4) and reports `error`.
std::unique_ptr<GraspTask> LookingTask(Recorder& out, double error) {
  return std::make_unique<GraspTask>(
      GraspTaskParams{}, out, [](const LiftQuery&, LiftPath&, std::string&) { return false; },
      [error](const Eigen::Vector3d&, std::vector<double>& head, double& e) {
        head = {0.1, 0.2, 0.3, 0.4};
        e = error;
        return true;
      });
}

TEST(GraspTaskLookTest, AFoundTargetOffTheCentreIsLookedAtAndThePlanMadeOnTheNextScene) {
  Recorder out;
  auto task = LookingTask(out, 0.4);
  const auto t = [](double s) { return nanoseconds(static_cast<std::int64_t>(s * 1e9)); };
  task->Start(t(0));
  task->SetPeersReady(true, t(0));
  task->OnHeadPosition({0, 0, 0, 0});
  task->OnScene("box", t(0.1), Eigen::Vector3d(0.6, 0.1, 1.0));
  ASSERT_EQ(task->phase(), TaskPhase::kLooking);
  ASSERT_EQ(out.executes.size(), 1u);
  EXPECT_EQ(out.executes[0].eef, "head");
  EXPECT_EQ(out.executes[0].waypoints, (std::vector<double>{0, 0, 0, 0, 0.1, 0.2, 0.3, 0.4}));
  EXPECT_TRUE(out.plans.empty());
  task->OnScene("box", t(0.2), Eigen::Vector3d(0.6, 0.1, 1.0));  // still turning
  EXPECT_TRUE(out.plans.empty());
  const std::uint64_t look = out.executes[0].id;
  task->OnExecutionStatus(ExecReply{look, ExecState::kSucceeded, "", 1.0}, t(0.8));
  EXPECT_EQ(task->phase(), TaskPhase::kWaitingForScene);
  EXPECT_TRUE(out.plans.empty()) << "the plan waits for a scene seen from the new pose";
  task->OnScene("box", t(0.9), Eigen::Vector3d(0.6, 0.1, 1.0));
  EXPECT_EQ(task->phase(), TaskPhase::kPlanning);
  EXPECT_EQ(out.executes.size(), 1u) << "one look per run";
}

TEST(GraspTaskLookTest, ATargetNearTheCentreIsPlannedOnAtOnce) {
  Recorder out;
  auto task = LookingTask(out, 0.05);
  task->Start(nanoseconds(0));
  task->SetPeersReady(true, nanoseconds(0));
  task->OnHeadPosition({0, 0, 0, 0});
  task->OnScene("box", nanoseconds(100), Eigen::Vector3d(0.6, 0.1, 1.0));
  EXPECT_EQ(task->phase(), TaskPhase::kPlanning);
  EXPECT_TRUE(out.executes.empty());
}

TEST(GraspTaskLookTest, AFailedLookStillPlans) {
  Recorder out;
  auto task = LookingTask(out, 0.4);
  task->Start(nanoseconds(0));
  task->SetPeersReady(true, nanoseconds(0));
  task->OnHeadPosition({0, 0, 0, 0});
  task->OnScene("box", nanoseconds(100), Eigen::Vector3d(0.6, 0.1, 1.0));
  ASSERT_EQ(task->phase(), TaskPhase::kLooking);
  task->OnExecutionStatus(ExecReply{out.executes[0].id, ExecState::kFailed, "no head", 0.0},
                          nanoseconds(200));
  EXPECT_EQ(task->phase(), TaskPhase::kWaitingForScene);
  EXPECT_NE(task->summary().message.find("no head"), std::string::npos);
  task->OnScene("box", nanoseconds(300), Eigen::Vector3d(0.6, 0.1, 1.0));
  EXPECT_EQ(task->phase(), TaskPhase::kPlanning);
}

TEST(GraspTaskParamsTest, InvalidParamsNameTheField) {
  Recorder out;
  const auto lift = [](const LiftQuery&, LiftPath&, std::string&) { return true; };
  GraspTaskParams p;
  p.approach_timeout_s = 0.0;
  try {
    GraspTask t(p, out, lift);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("approach_timeout_s"), std::string::npos);
  }
  p = GraspTaskParams{};
  p.eef = "";
  EXPECT_THROW(GraspTask(p, out, lift), InputError);
  p = GraspTaskParams{};
  EXPECT_THROW(GraspTask(p, out, LiftFunction{}), InputError);
  p = GraspTaskParams{};
  p.search_poses.pop_back();
  try {
    GraspTask t(p, out, lift);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("search_poses"), std::string::npos);
  }
}

}  // namespace
}  // namespace ambidex::grasp_task
