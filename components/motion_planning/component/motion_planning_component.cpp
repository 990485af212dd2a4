#include "components/motion_planning/component/motion_planning_component.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <span>
#include <utility>

#include <fmt/format.h>

#include "components/motion_planning/component/start_repair.hpp"
#include "components/motion_planning/grasp_check.hpp"
#include "components/motion_planning/grasp_planning_problem.hpp"
#include "components/motion_planning/rrt_connect.hpp"
#include "components/motion_planning/shortcut_smoother.hpp"
#include "framework/common/error.hpp"
#include "framework/conversions/scene_message.hpp"
#include "framework/msgs/pose_conversion.hpp"
#include "framework/robotics/scene/scene_average.hpp"
#include "framework/robotics/scene/scene_loader.hpp"
#include "framework/runtime/executor/async_job.hpp"

namespace ambidex::planning {

using component::CallbackReturn;
using component::ParamSpec;
using component::ParamType;
using component::Qos;

namespace {

using SteadyClock = std::chrono::steady_clock;

double MsSince(SteadyClock::time_point t) {
  return std::chrono::duration<double, std::milli>(SteadyClock::now() - t).count();
}

ParamSpec Spec(const char* name, ParamType type, component::ParamValue value, double min,
               bool min_exclusive, const char* description) {
  ParamSpec p;
  p.name = name;
  p.type = type;
  p.default_value = std::move(value);
  p.min = min;
  p.min_exclusive = min_exclusive;
  p.description = description;
  p.read_only = true;
  return p;
}

/// Sets `joint` to `value` in the start list (replacing the file's entry if there is one).
void SetStart(scene::Scene& scene, const std::string& joint, double value) {
  for (scene::JointValue& v : scene.start) {
    if (v.joint == joint) {
      v.value = value;
      return;
    }
  }
  scene.start.push_back({joint, value, {}});
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names)
    out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

MotionPlanningComponent::MotionPlanningComponent(const component::ComponentOptions& options)
    : Component(options) {
  DeclareParam(
      component::RequiredString("scene", "scene file: robot, start, obstacles, target, grasps"));
  DeclareParam(Spec("default_timeout_ms", ParamType::kDouble, 5000.0, 0.0, true,
                    "planning timeout when a request's timeout_s <= 0 [ms]"));
  DeclareParam(Spec("threads", ParamType::kInt, std::int64_t{0}, 0.0, false,
                    "MultiEEF-RRT concurrency; 0: TBB's default"));
  DeclareParam<bool>("hip", false, "plan with the hip joints in front of each arm", true);
  DeclareParam(Spec("clearance", ParamType::kDouble, GraspProblemParams{}.clearance, 0.0, false,
                    "distance planned paths keep from every body but the target [m], >= the "
                    "1 cm world margin"));
  DeclareParam(component::ReadOnlyNumber("approach_distance",
                                         GraspProblemParams{}.approach_distance,
                                         "grasp paths end with a straight approach along the TCP's "
                                         "axis from a pre-grasp this far back [m]; 0: none",
                                         0.0, false, 0.3));
  DeclareParam(component::ReadOnlyNumber("ik_limit_margin", GraspProblemParams{}.ik_limit_margin,
                                         "IK solutions (goals and approach lines) keep this far "
                                         "inside every joint limit [rad]",
                                         0.0, false, 0.2));
  DeclareParam(Spec("shortcuts", ParamType::kInt, std::int64_t{300}, 0.0, false,
                    "shortcut smoothing cycles; 0: none"));
  DeclareParam(Spec("ik_attempts", ParamType::kInt, std::int64_t{IkParams{}.max_attempts}, 1.0,
                    false, "IK restarts per grasp before it counts as unreachable"));
  DeclareParam<bool>("refuse_unreachable", GraspProblemParams{}.refuse_unreachable,
                     "refuse grasps beyond reach or with the hand in another body before any IK",
                     true);
  DeclareParam(Spec("start_limit_tolerance", ParamType::kDouble, 0.02, 0.0, false,
                    "robot/joint_state values this far outside a joint limit are clamped [rad]"));
  DeclareParam(Spec("start_repair_offset", ParamType::kDouble, StartRepairParams{}.max_offset, 0.0,
                    false,
                    "a start inside the safety margin (not touching) is moved up to this far "
                    "per joint out of it, the path keeps the believed start first; 0: off [rad]"));

  DeclareInputPort<ambidex_msgs_PlanRequest>(
      "plan_request", "planning/plan_request", Qos::Reliable(10),
      [this](const ambidex_msgs_PlanRequest& msg) { OnRequest(msg); });
  DeclareInputPort<ambidex_msgs_PlanCancel>(
      "plan_cancel", "planning/plan_cancel", Qos::Reliable(10),
      [this](const ambidex_msgs_PlanCancel& msg) { OnCancel(msg); });
  DeclareInputPort<ambidex_msgs_Scene>("scene", "perception/scene", Qos::Latched(1),
                                       [this](const ambidex_msgs_Scene& msg) { OnScene(msg); });
  DeclareInputPort<ambidex_msgs_JointState>(
      "joint_state", "robot/joint_state", Qos::Reliable(10),
      [this](const ambidex_msgs_JointState& msg) { OnJointState(msg); });
  result_out_ = DeclareOutputPort<ambidex_msgs_PlanResult>("plan_result", "planning/plan_result",
                                                           Qos::Latched(10));
}

MotionPlanningComponent::~MotionPlanningComponent() {
  CancelAndWait();
}

CallbackReturn MotionPlanningComponent::on_configure() {
  scene_file_ = GetParam<std::string>("scene");
  default_timeout_ms_ = GetParam<double>("default_timeout_ms");
  threads_ = GetParam<int>("threads");
  hip_ = GetParam<bool>("hip");
  clearance_ = GetParam<double>("clearance");
  approach_distance_ = GetParam<double>("approach_distance");
  ik_limit_margin_ = GetParam<double>("ik_limit_margin");
  shortcuts_ = GetParam<int>("shortcuts");
  ik_attempts_ = GetParam<int>("ik_attempts");
  refuse_unreachable_ = GetParam<bool>("refuse_unreachable");
  start_limit_tolerance_ = GetParam<double>("start_limit_tolerance");
  start_repair_offset_ = GetParam<double>("start_repair_offset");
  if (start_repair_offset_ > StartRepairParams::kMaxOffset) {
    logger().error("parameter 'start_repair_offset' must be <= {} rad (got {})",
                   StartRepairParams::kMaxOffset, start_repair_offset_);
    return CallbackReturn::kFailure;
  }
  if (scene_file_.empty()) {
    logger().error(
        "parameter 'scene' is empty: a scene file is required (robot, eef file, start; the "
        "obstacles and target until perception/scene delivers a perceived scene)");
    return CallbackReturn::kFailure;
  }
  perceived_.clear();
  joint_names_.clear();
  joint_positions_.clear();
  // Throws InputError with file:line:col for a bad scene: the component enters the error state.
  base_ = std::make_unique<const GraspPlanningProblem>(scene_file_, ProblemParams("any", ""),
                                                       /*require_grasps=*/false);
  logger().info("planning in '{}' for end effectors [{}]", scene_file_, Join(base_->selected()));
  for (const GraspWarning& w : CheckGrasps(base_->scene(), base_->tree(), base_->end_effectors()))
    logger().warn("{}", w.Message());
  // The planner's trees, allocated and faulted in once, not in the first request.
  planner_ = std::make_unique<MultiEefRrt>(PlannerParams(1));
  std::vector<EefTask> tasks;
  for (const std::string& eef : base_->selected())
    tasks.push_back(base_->MakeSetup(eef).task);
  planner_->Prepare(tasks);
  return CallbackReturn::kSuccess;
}

CallbackReturn MotionPlanningComponent::on_deactivate() {
  CancelAndWait();
  return CallbackReturn::kSuccess;
}

CallbackReturn MotionPlanningComponent::on_cleanup() {
  CancelAndWait();
  base_.reset();
  return CallbackReturn::kSuccess;
}

CallbackReturn MotionPlanningComponent::on_shutdown() {
  CancelAndWait();
  return CallbackReturn::kSuccess;
}

void MotionPlanningComponent::CancelAndWait() {
  plan_token_.Cancel();
  if (job_) {
    job_->Cancel();
    job_->Wait();
  }
}

std::string MotionPlanningComponent::Validate(const Request& r, const scene::Scene& scene) const {
  if (r.mode != ambidex_msgs_PLAN_GRASP && r.mode != ambidex_msgs_PLAN_JOINTS)
    return fmt::format("invalid mode: {} is neither PLAN_GRASP nor PLAN_JOINTS", r.mode);
  if (r.scene_frames > kMaxSceneFrames)
    return fmt::format("invalid scene_frames: {} is beyond the {} perceived scenes kept",
                       r.scene_frames, kMaxSceneFrames);
  if (!std::isfinite(r.timeout_s))
    return fmt::format("invalid timeout_s: {} is not finite", r.timeout_s);
  if (r.timeout_s * 1e3 > TerminationCondition::kMaxTimeoutMs)
    return fmt::format("invalid timeout_s: {} is beyond {} s", r.timeout_s,
                       TerminationCondition::kMaxTimeoutMs * 1e-3);
  const std::vector<std::string>& known = base_->selected();
  const bool any = r.eef.empty() || r.eef == "any";
  if (!any && std::find(known.begin(), known.end(), r.eef) == known.end())
    return fmt::format("invalid eef: unknown end effector '{}' (known: any, {})", r.eef,
                       Join(known));
  if (r.mode == ambidex_msgs_PLAN_JOINTS) {
    if (any) return "invalid eef: PLAN_JOINTS needs one end effector, not 'any'";
    if (r.goal_names.empty()) return "invalid goal_names: PLAN_JOINTS needs a goal configuration";
    if (r.goal_names.size() != r.goal_positions.size())
      return fmt::format("invalid goal_positions: {} values for {} goal_names",
                         r.goal_positions.size(), r.goal_names.size());
    for (std::size_t i = 0; i < r.goal_positions.size(); ++i) {
      if (!std::isfinite(r.goal_positions[i]))
        return fmt::format("invalid goal_positions[{}]: {} for joint '{}' is not finite", i,
                           r.goal_positions[i], r.goal_names[i]);
    }
    return "";
  }
  if (!r.grasp.empty()) {
    if (any) return "invalid grasp: a grasp name needs one end effector, not 'any'";
    const scene::GraspSet* set = scene.target().GraspsFor(r.eef);
    bool found = false;
    if (set != nullptr) {
      for (const scene::Grasp& g : set->grasps)
        found = found || g.name == r.grasp;
    }
    if (!found)
      return fmt::format("invalid grasp: '{}' is not a grasp of end effector '{}' on the target",
                         r.grasp, r.eef);
  } else if (!any && scene.target().GraspsFor(r.eef) == nullptr) {
    return fmt::format("invalid eef: end effector '{}' has no grasps on the target", r.eef);
  }
  return "";
}

void MotionPlanningComponent::OnRequest(const ambidex_msgs_PlanRequest& msg) {
  const auto received = SteadyClock::now();
  Request r;
  r.id = msg.id;
  r.mode = static_cast<int>(msg.mode);
  r.eef = std::string(msgs::View(msg.eef));
  r.grasp = std::string(msgs::View(msg.grasp));
  r.goal_names = msgs::ToStrings(msg.goal_names);
  const auto positions = msgs::View(msg.goal_positions);
  r.goal_positions.assign(positions.begin(), positions.end());
  r.timeout_s = msg.timeout_s;
  r.seed = msg.seed;
  r.start_names = msgs::ToStrings(msg.start_names);
  const auto start = msgs::View(msg.start_positions);
  r.start_positions.assign(start.begin(), start.end());
  r.scene_frames = msg.scene_frames;

  Outcome reject;
  reject.id = r.id;
  // The scene and start this request is planned with, fixed now (a snapshot for the arena).
  auto scene = std::make_shared<scene::Scene>();
  if (busy_.load()) {
    reject.reason = "busy";
  } else if (base_ == nullptr) {
    reject.reason = "not configured";
  } else {
    *scene = PlanningScene(r.scene_frames);
    reject.reason = Validate(r, *scene);
    if (reject.reason.empty()) reject.reason = ResolveStart(r, *scene);
  }
  if (!reject.reason.empty()) {
    logger().warn("plan request {} rejected: {}", r.id, reject.reason);
    Publish(reject);
    return;
  }

  busy_ = true;
  running_id_ = r.id;
  plan_token_.Reset();
  auto outcome = std::make_shared<Outcome>();
  job_ = RunAsync([this, r, outcome, scene](
                      const component::CancelToken& token) { *outcome = Plan(r, *scene, token); },
                  [this, outcome, received](std::exception_ptr error) {
                    if (error) {  // Plan() catches everything; kept for safety
                      outcome->success = false;
                      outcome->reason = "internal error";
                    }
                    outcome->total_ms = MsSince(received);
                    busy_ = false;
                    job_.reset();
                    logger().info("plan request {}: {}", outcome->id,
                                  outcome->success ? "success" : outcome->reason);
                    Publish(*outcome);
                  });
}

scene::Scene MotionPlanningComponent::PlanningScene(std::uint32_t frames) const {
  if (perceived_.empty()) return base_->scene();
  const std::size_t n =
      std::min<std::size_t>(std::max<std::uint32_t>(frames, 1), perceived_.size());
  if (n == 1) return *perceived_.back();
  std::vector<const scene::Scene*> last;
  for (std::size_t i = perceived_.size() - n; i < perceived_.size(); ++i)
    last.push_back(perceived_[i].get());
  return scene::AverageBodyPoses(last);
}

void MotionPlanningComponent::OnScene(const ambidex_msgs_Scene& msg) {
  if (base_ == nullptr) return;
  try {
    auto scene = std::make_shared<scene::Scene>(conversions::FromSceneMessage(msg, base_->scene()));
    // Grasps for an end effector the robot does not have would never be planned: say so now.
    for (const scene::GraspSet& set : scene->target().grasps) {
      const auto& known = base_->selected();
      if (std::find(known.begin(), known.end(), set.end_effector) == known.end()) {
        throw InputError(fmt::format("grasps: unknown end effector '{}' (known: {})",
                                     set.end_effector, Join(known)));
      }
    }
    const bool first = perceived_.empty();
    if (perceived_.size() == kMaxSceneFrames) perceived_.pop_front();
    perceived_.push_back(std::move(scene));
    scenes_received_.fetch_add(1);
    if (first) {
      logger().info("planning in the perceived scene (target '{}', {} obstacles) from now on",
                    perceived_.back()->target().name, perceived_.back()->obstacles.size());
    }
  } catch (const InputError& e) {
    logger().error("perceived scene ignored: {}", e.what());
  }
}

void MotionPlanningComponent::OnJointState(const ambidex_msgs_JointState& msg) {
  if (msg.names._length != msg.position._length) {
    logger().warn("robot/joint_state ignored: {} names, {} positions", msg.names._length,
                  msg.position._length);
    return;
  }
  // Reuses the vectors (and the strings' buffers) when the joint list stays the same.
  joint_names_.resize(msg.names._length);
  for (std::uint32_t i = 0; i < msg.names._length; ++i) {
    const std::string_view name = msgs::View(msg.names._buffer[i]);
    if (joint_names_[i] != name) joint_names_[i].assign(name);
  }
  const auto position = msgs::View(msg.position);
  joint_positions_.assign(position.begin(), position.end());
}

std::string MotionPlanningComponent::ResolveStart(const Request& r, scene::Scene& scene) const {
  const model::KinematicTree& tree = base_->tree();
  // "" when `value` is a valid start of `joint` (then clamped into the limits in `out`).
  const auto check = [&](const std::string& joint, double value, const std::string& name_field,
                         const std::string& value_field, double tolerance,
                         double& out) -> std::string {
    const int j = tree.FindJoint(joint);
    if (j < 0 || !tree.joint(j).movable())
      return fmt::format("invalid {}: '{}' is not a movable joint of the robot", name_field, joint);
    if (!std::isfinite(value))
      return fmt::format("invalid {}: {} for joint '{}' is not finite", value_field, value, joint);
    const int dof = tree.DofIndex(joint);
    const double lo = tree.lower_limits()[dof], hi = tree.upper_limits()[dof];
    if (value < lo - tolerance || value > hi + tolerance) {
      return fmt::format("invalid {}: {} for joint '{}' is outside its limits [{}, {}]",
                         value_field, value, joint, lo, hi);
    }
    out = std::clamp(value, lo, hi);
    return "";
  };
  if (!r.start_names.empty() || !r.start_positions.empty()) {
    if (r.start_names.size() != r.start_positions.size())
      return fmt::format("invalid start_positions: {} values for {} start_names",
                         r.start_positions.size(), r.start_names.size());
    for (std::size_t i = 0; i < r.start_names.size(); ++i) {
      double value = 0.0;
      const std::string why =
          check(r.start_names[i], r.start_positions[i], fmt::format("start_names[{}]", i),
                fmt::format("start_positions[{}]", i), 0.0, value);
      if (!why.empty()) return why;
      SetStart(scene, r.start_names[i], value);
    }
    return "";
  }
  for (std::size_t i = 0; i < joint_names_.size(); ++i) {
    const int j = tree.FindJoint(joint_names_[i]);
    if (j < 0 || !tree.joint(j).movable()) continue;  // not a joint of this robot's model
    double value = 0.0;
    const std::string why =
        check(joint_names_[i], joint_positions_[i], fmt::format("robot/joint_state.names[{}]", i),
              fmt::format("robot/joint_state.position[{}]", i), start_limit_tolerance_, value);
    if (!why.empty()) return why;
    SetStart(scene, joint_names_[i], value);
  }
  return "";
}

void MotionPlanningComponent::OnCancel(const ambidex_msgs_PlanCancel& msg) {
  if (!busy_.load() || (msg.id != 0 && msg.id != running_id_)) {
    logger().info("cancel {} ignored: no such running request", msg.id);
    return;
  }
  plan_token_.Cancel();
  if (job_) job_->Cancel();
}

GraspProblemParams MotionPlanningComponent::ProblemParams(const std::string& eef,
                                                          const std::string& grasp) const {
  GraspProblemParams params;
  params.eef = eef;
  params.grasp = grasp;
  params.hip = hip_;
  params.clearance = clearance_;
  params.approach_distance = approach_distance_;
  params.ik_limit_margin = ik_limit_margin_;
  params.refuse_unreachable = refuse_unreachable_;
  return params;
}

MultiEefParams MotionPlanningComponent::PlannerParams(std::uint64_t seed) const {
  MultiEefParams mp;
  mp.seed = seed;
  mp.shortcut.cycles = shortcuts_;
  mp.threads = threads_;
  mp.ik.max_attempts = ik_attempts_;
  return mp;
}

MotionPlanningComponent::Outcome MotionPlanningComponent::Plan(
    const Request& r, const scene::Scene& scene, const component::CancelToken& job_token) const {
  Outcome out;
  out.id = r.id;
  try {
    const double timeout_ms = r.timeout_s > 0.0 ? r.timeout_s * 1e3 : default_timeout_ms_;
    const auto ptc =
        TerminationCondition::AfterMs(timeout_ms) | TerminationCondition::Cancelled(plan_token_);
    const GraspProblemParams params = ProblemParams(r.eef.empty() ? "any" : r.eef, r.grasp);
    const bool grasp_mode = r.mode == ambidex_msgs_PLAN_GRASP;
    const GraspPlanningProblem problem(scene, params, /*require_grasps=*/grasp_mode);
    if (job_token.cancelled() || ptc()) {
      out.reason = ptc.Check() == StopReason::kTimeout ? "timeout" : "cancelled";
      return out;
    }
    if (grasp_mode) {
      // One planner for every request (one runs at a time), prepared at configure.
      MultiEefRrt& planner = *planner_;
      MultiEefParams planner_params = PlannerParams(r.seed);
      problem.ConfigurePlanner(planner_params);
      planner.SetParams(planner_params);
      std::vector<EefTask> tasks = problem.MakeTasks();
      if (tasks.empty()) {  // every grasp refused (GraspPlanningProblem::refused)
        out.reason = problem.FailureReason(PlannerStatus::kNoIkSolution);
        return out;
      }
      std::vector<std::vector<double>> believed;
      for (EefTask& task : tasks)
        believed.push_back(Repair(problem, task, r.seed));
      const MultiEefResult res = planner.Solve(tasks, ptc);
      out.planning_ms = res.planning_ms;
      out.smoothing_ms = res.smoothing_ms;
      if (!IsSuccess(res.status)) {
        out.reason = problem.FailureReason(res.status);
        return out;
      }
      out.success = true;
      out.eef = res.eef;
      out.grasp = res.grasp;
      out.target_in_base = scene.robot_pose.inverse() * scene.target().shape.pose;
      out.joints = res.joints;
      out.waypoints = res.path.data();
      const auto winner = static_cast<std::size_t>(res.eef_index);
      if (winner < tasks.size() && tasks[winner].start != believed[winner])
        out.waypoints.insert(out.waypoints.begin(), believed[winner].begin(),
                             believed[winner].end());
      return out;
    }
    // PLAN_JOINTS: Bi-RRT to the exact goal on the chain of the one end effector.
    EefSetup s = problem.MakeSetup(r.eef);
    const std::vector<double> believed = Repair(problem, s.task, r.seed);
    std::vector<double> goal = s.task.start;
    for (std::size_t i = 0; i < r.goal_names.size(); ++i) {
      int column = -1;
      try {
        column = s.task.chain->ColumnOfJoint(problem.tree().JointIndex(r.goal_names[i]));
      } catch (const InputError&) {
      }
      if (column < 0) {
        out.reason = fmt::format("invalid goal_names[{}]: joint '{}' is not in the chain of '{}'",
                                 i, r.goal_names[i], r.eef);
        return out;
      }
      goal[static_cast<std::size_t>(column)] = r.goal_positions[i];
    }
    RRTConnectParams rrt;
    rrt.seed = r.seed;
    RRTConnect planner(s.space, *s.task.state_checker, *s.task.motion_checker, rrt);
    const auto t1 = SteadyClock::now();
    PlanResult res = planner.Solve(s.task.start, goal, ptc);
    out.planning_ms = MsSince(t1);
    if (!IsSuccess(res.status)) {
      out.reason = std::string(ToString(res.status));
      return out;
    }
    const auto t2 = SteadyClock::now();
    if (shortcuts_ > 0) {
      ShortcutParams sp;
      sp.cycles = shortcuts_;
      sp.seed = r.seed;
      ShortcutSmoother smoother(s.space, *s.task.motion_checker, sp);
      smoother.Smooth(res.path, ptc);
    }
    out.smoothing_ms = MsSince(t2);
    out.success = true;
    out.eef = r.eef;
    out.joints = s.task.chain->joint_names();
    out.waypoints = res.path.data();
    if (s.task.start != believed)
      out.waypoints.insert(out.waypoints.begin(), believed.begin(), believed.end());
  } catch (const std::exception& e) {
    out.success = false;
    out.reason = e.what();
  }
  return out;
}

std::vector<double> MotionPlanningComponent::Repair(const GraspPlanningProblem& problem,
                                                    EefTask& task, std::uint64_t seed) const {
  std::vector<double> believed = task.start;
  if (start_repair_offset_ <= 0.0) return believed;
  StartRepairParams p;
  p.max_offset = start_repair_offset_;
  p.seed = seed;
  const StartRepairResult res = RepairStart(problem, task, p);
  if (res.status != StartRepairStatus::kValid) {
    logger().info("start of '{}' {} (moved {:.4f} rad): {}", task.eef, ToString(res.status),
                  res.offset, res.detail.empty() ? "-" : res.detail);
  }
  return believed;
}

void MotionPlanningComponent::Publish(const Outcome& o) {
  ambidex_msgs_PlanResult& m = *result_msg_;
  m.header.stamp = msgs::ToTime(Now());
  msgs::SetString(m.header.frame_id, "");
  m.id = o.id;
  m.success = o.success;
  msgs::SetString(m.reason, o.reason);
  msgs::SetString(m.eef, o.eef);
  msgs::SetString(m.grasp, o.grasp);
  msgs::SetString(m.path.header.frame_id, "");
  m.path.header.stamp = m.header.stamp;
  msgs::Assign(m.path.names, o.joints);
  m.path.waypoint_count =
      o.joints.empty() ? 0 : static_cast<std::uint32_t>(o.waypoints.size() / o.joints.size());
  msgs::Assign(m.path.waypoints, std::span<const double>(o.waypoints));
  msgs::Assign(m.path.time_from_start, std::span<const double>());
  m.timings.planning_ms = o.planning_ms;
  m.timings.smoothing_ms = o.smoothing_ms;
  m.timings.total_ms = o.total_ms;
  m.has_target = o.target_in_base.has_value();
  msgs::FromIsometry(o.target_in_base.value_or(Eigen::Isometry3d::Identity()), m.target);
  result_out_.Publish(m);
}

}  // namespace ambidex::planning
