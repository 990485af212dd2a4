#pragma once
/// @file
/// The grasp task's state machine (issue 5, paper section VI): wait for the perceived scene,
/// request a MultiEEF-RRT plan with no end-effector selection, execute it with visual correction
/// and compliance, close the hand, check that the target is held, lift it a few centimetres,
/// report success (or failure with a reason).
///
///   waiting_for_scene [-> searching] [-> looking] -> planning -> approaching -> closing ->
///   lifting -> succeeded
///   approaching -> backing_off -> waiting_for_scene -> planning -> approaching (recovery)
///   any phase before succeeded -> failed (reason)
/// When no scene has come search_after_s after the start, the head searches for the target: a
/// head-only path (eef "head") through search_poses; the first scene cancels it and the task
/// plans. A search that ends without a scene fails with "target not seen".
/// The first scene that shows the target off the image centre (more than look_min_error) turns
/// the head to it (looking: a head-only path to the pose the AimFunction gives) and the plan is
/// made on the scene that follows, with the target's surroundings in view.
/// A failed plan is retried (plan_attempts in all) with another planner seed on the body poses
/// averaged over retry_scene_frames fresh perceived scenes (PlanRequest.scene_frames): the task
/// goes back to waiting_for_scene until they have come, and each retry is recorded in the
/// summary with its cause and announced in the status ("retry k of n: ...").
/// An approach that stalls or stops on a collision force (recovery.hpp) is recovered up to
/// recovery_attempts times: the arm backs off along the executed part of the path (through the
/// execution, so within the joint and velocity limits; two requests, MakeBackoff; without visual
/// correction, and without compliance, since the contact that stopped the approach would stop the
/// back-off at once), the head looks again at the target where it was last seen (or searches
/// for it), the task waits for recovery_scenes fresh scenes and re-plans without the
/// failed grasps, the other hand first, then the remaining grasps one by one (RecoveryChoices).
/// Each attempt is recorded in the summary (RecoveryRecord) and announced in the status ("recovery
/// k of n: ...").
///
/// Why DDS-free: the sequence, its id filtering and its per-phase timeouts are the logic worth
/// testing; the component (component/grasp_task_component.hpp) only converts messages. Inputs
/// are plain structs, outputs go through GraspTaskOutputs, time is whatever clock the caller
/// passes (the component passes its own clock: simulation time in the demo), so unit tests drive
/// every path with fake messages and fake time.
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "components/grasp_task/recovery.hpp"

namespace ambidex::grasp_task {

/// The phases; ToString gives the names published in task/status (`state`).
enum class TaskPhase {
  kIdle,             ///< not started
  kWaitingForScene,  ///< waiting for perception/scene and for the peers' readers
  kSearching,        ///< no scene yet: the head follows the search path
  kLooking,          ///< the target found: the head turns to it before the plan
  kPlanning,         ///< plan request sent, waiting for its result
  kApproaching,      ///< executing the plan (visual correction, compliance)
  kBackingOff,       ///< the approach stopped: retracing its executed part before a re-plan
  kClosing,          ///< hand close sent, waiting for the hand to hold the target
  kLifting,          ///< executing the lift path
  kSucceeded,
  kFailed
};
/// "idle", "waiting_for_scene", "searching", "looking", "planning", "approaching",
/// "backing_off", "closing", "lifting", "succeeded", "failed".
const char* ToString(TaskPhase phase);
/// True for succeeded and failed.
bool IsFinal(TaskPhase phase);

/// Settings of the task. Times are on the caller's clock (simulation time in the demo), except
/// plan_timeout_s, which the planner measures on the wall clock.
struct GraspTaskParams {
  std::string eef = "any";           ///< "any": MultiEEF-RRT picks the hand
  double plan_timeout_s = 10.0;      ///< the planner's budget (PlanRequest.timeout_s) [s]
  std::uint64_t seed = 1;            ///< PlanRequest.seed
  bool visual_correction = true;     ///< for the approach (the lift never uses it)
  bool compliance = true;            ///< obey the reactive layer (approach and lift)
  double scene_timeout_s = 30.0;     ///< waiting_for_scene
  double planning_timeout_s = 60.0;  ///< planning (plan_timeout_s plus transport and setup)
  double approach_timeout_s = 60.0;  ///< approaching
  double close_timeout_s = 5.0;      ///< closing
  double grasp_settle_s = 0.5;       ///< a hand closed on nothing for this long: grasp not taken
  double lift_timeout_s = 30.0;      ///< lifting
  double progress_step = 0.1;        ///< republish the status when progress advanced this much
  /// Plan requests per run: a failed plan is retried on the next perceived scene, with the seed
  /// plus the attempt number, until this many failed (>= 1).
  int plan_attempts = 3;
  /// A retried plan waits for this many fresh scenes and is planned on their averaged body poses
  /// (a localization's noise per frame can block a grasp the true scene leaves free), in [1, 30].
  /// A recovery's re-plan is made on the latest scene: its head has just moved (the gaze during
  /// the back-off, a look), and a scene perceived from another head pose carries another head
  /// encoder error, which an average would mix in (a 3-scene average after a look placed a grasp
  /// about 5 mm off).
  int retry_scene_frames = 10;
  /// Start the head's search this long after the start when no scene has come [s]; <= 0: never.
  double search_after_s = 1.0;
  double search_timeout_s = 40.0;  ///< searching and looking
  /// Approach stalls and collision stops recovered per run (back off, re-perceive, re-plan
  /// without the failed grasp), in [0, 20]; 0: such a stop fails the task. Two let a run try
  /// the other hand and then one more grasp; each attempt costs about an approach and its
  /// back-off (10 to 20 s simulated), so a run that keeps failing still ends in about a minute.
  int recovery_attempts = 2;
  double backoff_timeout_s = 30.0;  ///< backing_off
  /// Scenes perceived after the back-off before the re-plan, in [1, 100]: the first may come
  /// from a frame taken while the arm still moved (perception's latency).
  int recovery_scenes = 3;
  /// Turn the head to the target before planning when it is further than this from the image
  /// centre [rad]; <= 0: never.
  double look_min_error = 0.1;
  /// The head joints of the search path (the execution's head-only request) and the poses it
  /// visits, row-major (search_joints.size() values per pose): the sideboard ahead at three
  /// heights, each straight ahead and turned to both sides. Empty: no search.
  std::vector<std::string> search_joints{"neck_1_pitch", "neck_2_roll", "neck_3_yaw", "head_tilt"};
  std::vector<double> search_poses{-0.4, 0, 0,    -0.4, -0.4, 0, 0.5, -0.4, -0.4, 0, -0.5, -0.4,
                                   -0.6, 0, -0.5, -0.6, -0.6, 0, 0,   -0.6, -0.6, 0, 0.5,  -0.6,
                                   -0.2, 0, 0.5,  -0.2, -0.2, 0, 0,   -0.2, -0.2, 0, -0.5, -0.2};

  /// @throws InputError naming the first field that is out of range.
  void Validate() const;
};

/// Inputs (copied out of the messages by the component).
struct PlanReply {
  std::uint64_t id = 0;
  bool success = false;
  std::string reason;
  std::string eef;
  std::string grasp;
  std::vector<std::string> joints;
  std::vector<double> waypoints;  ///< row-major, joints.size() per waypoint
  /// The target's pose (base_link) the plan was made for (PlanResult.target), when given.
  std::optional<Eigen::Isometry3d> target;
  double planning_ms = 0.0;
  double smoothing_ms = 0.0;
  double total_ms = 0.0;
};

enum class ExecState { kIdle, kRunning, kPaused, kSucceeded, kFailed, kStopped };

struct ExecReply {
  std::uint64_t id = 0;
  ExecState state = ExecState::kIdle;
  std::string reason;
  double progress = 0.0;
  std::uint32_t segment = 0;  ///< the path segment of the temporary goal
};

struct HandReply {
  std::string eef;
  bool closed = false;
  std::string grasped_object;  ///< "" when nothing is held
  std::uint64_t last_command_id = 0;
};

/// Outputs.
struct PlanCommand {
  std::uint64_t id = 0;
  std::string eef;
  double timeout_s = 0.0;
  std::uint64_t seed = 1;
  std::string grasp;  ///< "" for any grasp of eef (a recovery names one)
  /// Perceived scenes whose body poses the planner averages (PlanRequest.scene_frames).
  int scene_frames = 1;
};

struct ExecuteCommand {
  std::uint64_t id = 0;
  std::string eef;
  std::string grasp;  ///< "" for the lift
  std::vector<std::string> joints;
  std::vector<double> waypoints;  ///< row-major
  bool visual_correction = false;
  bool compliance = false;
  /// The target pose the path was planned for (ExecuteRequest.planned_target).
  std::optional<Eigen::Isometry3d> planned_target;
};

struct HandCloseCommand {
  std::uint64_t id = 0;
  std::string eef;
};

/// What the task has done so far; times on the caller's clock.
struct TaskSummary {
  TaskPhase phase = TaskPhase::kIdle;
  std::string message;  ///< details: progress, or the failure reason
  std::string failure;  ///< the failure reason ("" unless failed)
  std::string target;   ///< the scene's target object
  std::string eef;
  std::string grasp;
  double planning_ms = 0.0;
  double smoothing_ms = 0.0;
  double plan_total_ms = 0.0;
  double approach_s = 0.0;  ///< execute request -> SUCCEEDED of the approach
  double lift_s = 0.0;      ///< execute request -> SUCCEEDED of the lift
  double progress = 0.0;    ///< of the current execution
  /// One entry per retry: "planning: <the planner's reason>".
  std::vector<std::string> retries;
  /// One entry per recovery attempt, in order.
  std::vector<RecoveryRecord> recoveries;
};

/// Where the task's commands go (the component publishes them; tests record them).
class GraspTaskOutputs {
 public:
  virtual ~GraspTaskOutputs() = default;
  virtual void SendPlanRequest(const PlanCommand& command) = 0;
  virtual void SendPlanCancel(std::uint64_t id) = 0;
  virtual void SendExecute(const ExecuteCommand& command) = 0;
  virtual void SendExecuteCancel(std::uint64_t id) = 0;
  virtual void SendHandClose(const HandCloseCommand& command) = 0;
  /// On every phase change and when the progress advanced by params.progress_step.
  virtual void PublishStatus(const TaskSummary& summary) = 0;
};

/// The lift: from the believed configuration, a C-space path (chain-local waypoints, row-major,
/// the first one the current configuration) that raises the TCP of `eef`. On failure it returns
/// false and sets `reason`.
struct LiftQuery {
  std::string eef;
  std::vector<std::string> joints;  ///< the planned chain's joints (the path's names)
};
/// A lift path over `joints` (empty: the query's joints; else e.g. the hip + arm chain of the
/// same end effector, which the execution accepts too).
struct LiftPath {
  std::vector<std::string> joints;
  std::vector<double> waypoints;  ///< row-major, one row per waypoint
};
using LiftFunction =
    std::function<bool(const LiftQuery& query, LiftPath& path, std::string& reason)>;
/// Where the head looks at a point (base frame): fills the search_joints' values that put it at
/// the image centre and the point's present angle from the centre [rad]; false when it cannot.
using AimFunction =
    std::function<bool(const Eigen::Vector3d& point, std::vector<double>& head, double& error)>;
/// The believed configuration of `joints`, within their limits (where a back-off starts); false
/// when it is not known.
using ConfigurationFunction =
    std::function<bool(const std::vector<std::string>& joints, std::vector<double>& q)>;

/// The task. Not thread-safe: call it from one thread (the component's callbacks).
class GraspTask final {
 public:
  /// @param outputs receives the commands; must outlive the task.
  /// @param lift computes the lift path when the hand holds the target.
  /// @param configuration where a back-off starts (empty: at the path point the approach reached).
  /// @throws InputError when params are invalid.
  GraspTask(GraspTaskParams params, GraspTaskOutputs& outputs, LiftFunction lift,
            AimFunction aim = {}, ConfigurationFunction configuration = {});

  /// Enters waiting_for_scene (from any phase: a restart forgets the previous run).
  void Start(std::chrono::nanoseconds now);
  /// The perceived scene arrived (its target object's name, and where the target is when known).
  void OnScene(const std::string& target, std::chrono::nanoseconds now,
               const std::optional<Eigen::Vector3d>& target_position = std::nullopt);
  /// The target's grasps per end effector (of the latest scene): what a recovery re-plans with.
  void SetGrasps(std::vector<EefGrasps> grasps) { grasps_ = std::move(grasps); }
  /// The believed positions of params().search_joints (from the joint state), where a search
  /// path starts.
  void OnHeadPosition(const std::vector<double>& position);
  /// Whether planning, execution and the hand have matched readers (commands sent before would
  /// be lost); the plan is requested only when they have.
  void SetPeersReady(bool ready, std::chrono::nanoseconds now);
  void OnPlanResult(const PlanReply& reply, std::chrono::nanoseconds now);
  void OnExecutionStatus(const ExecReply& reply, std::chrono::nanoseconds now);
  void OnHandState(const HandReply& reply, std::chrono::nanoseconds now);
  /// Checks the current phase's timeout (call it periodically).
  void Tick(std::chrono::nanoseconds now);

  TaskPhase phase() const { return summary_.phase; }
  const TaskSummary& summary() const { return summary_; }
  const GraspTaskParams& params() const { return params_; }
  /// Id of the last command of each kind (0 before the first).
  std::uint64_t plan_id() const { return plan_id_; }
  std::uint64_t execute_id() const { return execute_id_; }
  std::uint64_t hand_id() const { return hand_id_; }

 private:
  void Enter(TaskPhase phase, std::chrono::nanoseconds now, std::string message);
  void Fail(std::string reason, std::chrono::nanoseconds now);
  void MaybeRequestPlan(std::chrono::nanoseconds now);
  /// Starts the search (waiting_for_scene -> searching) when it is due.
  void MaybeSearch(std::chrono::nanoseconds now);
  void OnSearchStatus(const ExecReply& reply, std::chrono::nanoseconds now);
  /// Turns the head to the target (-> looking) when it is due; false when it is not.
  /// `again`: also after a look or a plan of this run (a recovery's re-perception).
  bool MaybeLook(const Eigen::Vector3d& target, std::chrono::nanoseconds now, bool again = false);
  void OnLookStatus(const ExecReply& reply, std::chrono::nanoseconds now);
  /// A failed plan: the next recovery choice, a retry on a fresh scene, or the failure.
  void OnPlanFailed(const std::string& reason, std::chrono::nanoseconds now);
  /// Sends the planned path (a well-formed `reply`) to the execution (-> approaching).
  void StartApproach(const PlanReply& reply, std::chrono::nanoseconds now);
  /// A running, paused or idle status of the approach or the lift.
  void OnPathProgress(const ExecReply& reply, bool approaching);
  void StartLift(std::chrono::nanoseconds now);
  /// The approach ended with `reply` (FAILED / STOPPED): starts a back-off (-> backing_off) when
  /// the stop is recovered and attempts are left; false when the task should fail.
  bool MaybeRecover(const ExecReply& reply, std::chrono::nanoseconds now);
  void OnBackoffStatus(const ExecReply& reply, std::chrono::nanoseconds now);
  /// Sends one leg of the back-off: the approach's hand along `waypoints`, without visual
  /// correction or compliance (the contact that stopped the approach would stop it at once).
  void SendBackoff(std::vector<double> waypoints);
  /// A re-plan of the recovery failed (`why`): plans the next choice, or fails the task.
  void NextRecoveryChoice(const std::string& why, std::chrono::nanoseconds now);
  /// Ends the run in the current attempt: the failure is the stop's, with `outcome` (so a run
  /// keeps the class of the stop it could not recover from).
  void FailRecovery(std::string outcome, std::chrono::nanoseconds now);
  /// Publishes the current attempt's status with `outcome` in `phase`.
  void EnterRecovery(TaskPhase phase, std::string outcome, std::chrono::nanoseconds now);
  double Seconds(std::chrono::nanoseconds since, std::chrono::nanoseconds now) const;
  double TimeoutOf(TaskPhase phase) const;

  GraspTaskParams params_;
  GraspTaskOutputs& out_;
  LiftFunction lift_;
  AimFunction aim_;
  TaskSummary summary_;
  std::chrono::nanoseconds phase_start_{0};
  std::chrono::nanoseconds empty_hand_since_{-1};
  bool scene_ = false;
  bool peers_ready_ = false;
  double published_progress_ = 0.0;
  std::uint64_t next_id_ = 1;
  std::uint64_t plan_id_ = 0;
  std::uint64_t execute_id_ = 0;
  std::uint64_t hand_id_ = 0;
  std::vector<std::string> joints_;  ///< of the plan (for the lift)
  std::vector<double> head_;         ///< the latest believed search_joints positions
  std::uint64_t search_id_ = 0;      ///< the search path's execute id (0: none)
  int plan_attempt_ = 0;             ///< plan requests sent in this run
  std::uint64_t look_id_ = 0;        ///< the look path's execute id (0: none yet this run)
  std::optional<Eigen::Vector3d> target_position_;  ///< of the latest scene
  ConfigurationFunction configuration_;
  std::vector<EefGrasps> grasps_;           ///< of the latest scene
  std::vector<double> approach_waypoints_;  ///< the running approach's path
  std::uint32_t approach_segment_ = 0;      ///< the furthest segment it reached
  double approach_progress_ = 0.0;          ///< and its progress
  std::vector<double> backoff_back_;        ///< the back-off's second path, sent after the retreat
  std::uint64_t backoff_id_ = 0;            ///< the back-off's execute id (0: none)
  std::vector<GraspChoice> failed_grasps_;  ///< the grasps whose approach stopped
  std::string stop_failure_;                ///< how the latest recovered approach ended
  bool recovering_ = false;                 ///< the next plans are the recovery's choices
  std::vector<GraspChoice> choices_;        ///< of the running recovery
  std::size_t choice_ = 0;                  ///< the one planned (or to plan) now
  int fresh_scenes_ = 0;                    ///< scenes since the back-off ended or the plan failed
};

}  // namespace ambidex::grasp_task
