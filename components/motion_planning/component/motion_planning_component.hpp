#pragma once
/// @file
/// planning::MotionPlanning: the DDS adapter around GraspPlanningProblem / MultiEEF-RRT (the
/// planners stay DDS-free). It answers one plan request at a time; planning runs in the
/// runtime's TBB arena (Component::RunAsync), so the executor thread never blocks and a cancel
/// message is handled while the planner runs.
///
/// @component
///   type: planning::MotionPlanning
///   inputs:
///     plan_request: ambidex::msgs::PlanRequest on "planning/plan_request" (reliable, depth 10)
///     plan_cancel: ambidex::msgs::PlanCancel on "planning/plan_cancel" (reliable, depth 10):
///       cancels the running request with the same id (id 0: whatever runs)
///     scene: ambidex::msgs::Scene on "perception/scene" (reliable, transient-local, depth 1):
///       the perceived scene; once one has arrived, requests are planned with its obstacles,
///       target and grasps instead of the scene file's (mapping:
///       framework/conversions/scene_message.hpp). The last kMaxSceneFrames are kept: a request
///       with scene_frames N > 1 is planned on the body poses averaged over the last N
///       (scene::AverageBodyPoses; fewer when fewer have come)
///     joint_state: ambidex::msgs::JointState on "robot/joint_state" (reliable, depth 10): the
///       robot's current configuration, the start of a request that gives none
///   outputs:
///     plan_result: ambidex::msgs::PlanResult on "planning/plan_result" (reliable,
///       transient-local, depth 10, so an executor that starts late still gets the last results)
///   params (all read-only):
///     scene (string, ""): scene file (docs/scene-format.md); required: it gives the robot, the eef
///     file and
///       the start configuration, and the obstacles, target and grasps until a perceived scene
///       arrives,
///     default_timeout_ms (double, 5000, > 0): used when a request's timeout_s is <= 0,
///     threads (int, 0, >= 0): MultiEEF-RRT concurrency (0: TBB's default),
///     hip (bool, false): plan with the hip joints in front of each arm,
///     clearance (double, 0.01 m): planned paths keep this far from every body but the target
///       (GraspProblemParams::clearance),
///     shortcuts (int, 300, >= 0): shortcut smoothing cycles,
///     ik_attempts (int, 25, >= 1): IK restarts per grasp before a grasp counts as unreachable
///       (with refuse_unreachable off, a large value makes an unreachable query run until its
///       timeout or a cancel),
///     refuse_unreachable (bool, true): refuse grasps beyond the arm's reach or with the hand in
///       another body before any IK (GraspProblemParams::refuse_unreachable); false: IK tries
///       every grasp,
///     start_limit_tolerance (double, 0.02, >= 0) [rad]: a robot/joint_state position at most
///       this far outside its joint limits (an encoder offset at a limit) is clamped into them,
///     start_repair_offset (double, 0.05, in [0, 0.5]) [rad]: a start inside the planner's
///       safety margin but touching nothing (encoder offsets on the hanging arm) is planned from
///       a nearby start at most this far per joint (start_repair.hpp, as MoveIt's
///       FixStartStateCollision); the path then starts with the believed start; 0: off.
///
/// The start of a plan, per joint of the robot: the request's start_names/start_positions when
/// given; else the latest robot/joint_state (matched by name; joints it does not name keep the
/// scene file's start); else the scene file's start.
///
/// Every request gets exactly one PlanResult with its id:
///   - invalid (bad mode, unknown eef or grasp, NaN/inf goal or timeout, goal names and
///     positions of different lengths, a start with an unknown joint, a NaN/inf or
///     out-of-limits value, in the request or in robot/joint_state): success = false, reason
///     "invalid <field>: <detail>" (field e.g. start_positions[2], robot/joint_state.position[5]);
///   - while another request is being planned: success = false, reason "busy" (no queue: the
///     caller decides whether to cancel the running one or retry);
///   - cancelled via plan_cancel: reason "cancelled"; otherwise the planner's status
///     ("timeout", "no_ik_solution", "invalid_start", ...), or on success eef, grasp, the
///     planned joints (path.names) and the smoothed, untimed path (waypoints row-major; path
///     starts at the start configuration above) plus planning / smoothing / total timings.
/// Each request builds a fresh GraspPlanningProblem from a snapshot of the scene and start taken
/// when the request arrives (a few ms, in the arena), so queries are independent (same seed,
/// same scene, same result) and a scene arriving during planning affects only later requests.
#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "components/motion_planning/grasp_planning_problem.hpp"
#include "components/motion_planning/multi_eef_rrt.hpp"
#include "components/motion_planning/termination_condition.hpp"
#include "framework/msgs/messages.hpp"
#include "framework/robotics/scene/scene.hpp"
#include "framework/runtime/component/component.hpp"

namespace ambidex::planning {

class MotionPlanningComponent final : public component::Component {
 public:
  static constexpr const char kType[] = "planning::MotionPlanning";
  static constexpr const char kDescription[] =
      "MultiEEF-RRT grasp planning: plan requests and cancels in; smoothed joint paths out";

  explicit MotionPlanningComponent(const component::ComponentOptions& options);
  ~MotionPlanningComponent() override;

  /// True while a request is being planned (thread-safe).
  bool busy() const { return busy_.load(); }
  /// Perceived scenes accepted so far (thread-safe).
  std::uint64_t scenes_received() const { return scenes_received_.load(); }

  /// Perceived scenes kept for PlanRequest.scene_frames (one second of 30 Hz frames).
  static constexpr std::uint32_t kMaxSceneFrames = 30;
  /// A plan request, copied out of its DDS sample.
  struct Request {
    std::uint64_t id = 0;
    int mode = 0;  ///< ambidex_msgs_PlanMode
    std::string eef;
    std::string grasp;
    std::vector<std::string> goal_names;
    std::vector<double> goal_positions;
    double timeout_s = 0.0;
    std::uint64_t seed = 1;
    std::vector<std::string> start_names;
    std::vector<double> start_positions;
    std::uint32_t scene_frames = 1;
  };
  /// What is published for one request.
  struct Outcome {
    std::uint64_t id = 0;
    bool success = false;
    /// PLAN_GRASP success: the target's pose in base_link the plan was made for.
    std::optional<Eigen::Isometry3d> target_in_base;
    std::string reason;
    std::string eef;
    std::string grasp;
    std::vector<std::string> joints;
    std::vector<double> waypoints;  ///< row-major, joints.size() per waypoint
    double planning_ms = 0.0;
    double smoothing_ms = 0.0;
    double total_ms = 0.0;
  };

 private:
  component::CallbackReturn on_configure() override;
  component::CallbackReturn on_deactivate() override;
  component::CallbackReturn on_cleanup() override;
  component::CallbackReturn on_shutdown() override;
  void OnRequest(const ambidex_msgs_PlanRequest& msg);
  void OnCancel(const ambidex_msgs_PlanCancel& msg);
  void OnScene(const ambidex_msgs_Scene& msg);
  void OnJointState(const ambidex_msgs_JointState& msg);
  /// "" when the request can be planned in `scene`, else the failure reason naming the field.
  std::string Validate(const Request& request, const scene::Scene& scene) const;
  /// The scene a request is planned in: the scene file's before any perceived scene, else the
  /// body poses averaged over the last `frames` perceived scenes (at least one, at most those
  /// kept).
  scene::Scene PlanningScene(std::uint32_t frames) const;
  /// Sets scene.start from the request or the latest joint state (see the class comment);
  /// returns "" or the failure reason naming the field.
  std::string ResolveStart(const Request& request, scene::Scene& scene) const;
  /// The problem's settings from the parameters (the same at configure and for every request),
  /// for end effector `eef` ("any") and `grasp` ("": all).
  GraspProblemParams ProblemParams(const std::string& eef, const std::string& grasp) const;
  /// The planner's settings from the parameters, with the request's seed.
  MultiEefParams PlannerParams(std::uint64_t seed) const;
  /// Runs in the arena: builds the problem and plans; never throws.
  Outcome Plan(const Request& request, const scene::Scene& scene,
               const component::CancelToken& job_token) const;
  /// Repairs a task's start (start_repair.hpp) when start_repair_offset > 0; returns the believed
  /// start (the task's start before), which the caller puts in front of the path if it differs.
  std::vector<double> Repair(const GraspPlanningProblem& problem, EefTask& task,
                             std::uint64_t seed) const;
  void Publish(const Outcome& outcome);
  void CancelAndWait();

  std::string scene_file_;
  double default_timeout_ms_ = 5000.0;
  int threads_ = 0;
  bool hip_ = false;
  double clearance_ = 0.01;
  double approach_distance_ = 0.05;
  double ik_limit_margin_ = 0.05;
  int shortcuts_ = 300;
  int ik_attempts_ = 25;
  bool refuse_unreachable_ = true;
  double start_limit_tolerance_ = 0.02;
  double start_repair_offset_ = 0.05;
  /// Loaded at configure with every end effector; used to validate requests.
  std::unique_ptr<const GraspPlanningProblem> base_;
  /// Built and prepared at configure (MultiEefRrt::Prepare), kept between requests; used by the one
  /// running request only.
  mutable std::unique_ptr<MultiEefRrt> planner_;
  /// The latest valid perceived scenes, oldest first (robot, eef file and start from the scene
  /// file); empty before the first.
  std::deque<std::shared_ptr<const scene::Scene>> perceived_;
  std::atomic<std::uint64_t> scenes_received_{0};
  /// The latest robot/joint_state (names and positions; empty before the first).
  std::vector<std::string> joint_names_;
  std::vector<double> joint_positions_;

  std::atomic<bool> busy_{false};
  std::uint64_t running_id_ = 0;
  CancelToken plan_token_;  ///< wired into the planner's termination condition
  std::shared_ptr<component::AsyncJob> job_;
  component::OutputPort<ambidex_msgs_PlanResult> result_out_;
  msgs::Sample<ambidex_msgs_PlanResult> result_msg_;
};

}  // namespace ambidex::planning
