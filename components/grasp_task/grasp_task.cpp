#include "components/grasp_task/grasp_task.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "framework/common/error.hpp"

namespace ambidex::grasp_task {

const char* ToString(TaskPhase phase) {
  switch (phase) {
    case TaskPhase::kIdle:
      return "idle";
    case TaskPhase::kWaitingForScene:
      return "waiting_for_scene";
    case TaskPhase::kSearching:
      return "searching";
    case TaskPhase::kLooking:
      return "looking";
    case TaskPhase::kPlanning:
      return "planning";
    case TaskPhase::kApproaching:
      return "approaching";
    case TaskPhase::kBackingOff:
      return "backing_off";
    case TaskPhase::kClosing:
      return "closing";
    case TaskPhase::kLifting:
      return "lifting";
    case TaskPhase::kSucceeded:
      return "succeeded";
    case TaskPhase::kFailed:
      return "failed";
  }
  return "unknown";
}

bool IsFinal(TaskPhase phase) {
  return phase == TaskPhase::kSucceeded || phase == TaskPhase::kFailed;
}

namespace {

void RequirePositive(double value, const char* field) {
  if (!std::isfinite(value) || value <= 0.0)
    throw InputError(
        fmt::format("grasp task: {} must be a finite number > 0 (got {})", field, value));
}

}  // namespace

void GraspTaskParams::Validate() const {
  if (eef.empty()) throw InputError("grasp task: eef must be 'any' or an end-effector name");
  RequirePositive(plan_timeout_s, "plan_timeout_s");
  RequirePositive(scene_timeout_s, "scene_timeout_s");
  RequirePositive(planning_timeout_s, "planning_timeout_s");
  RequirePositive(approach_timeout_s, "approach_timeout_s");
  RequirePositive(close_timeout_s, "close_timeout_s");
  RequirePositive(lift_timeout_s, "lift_timeout_s");
  if (!std::isfinite(grasp_settle_s) || grasp_settle_s < 0.0)
    throw InputError(
        fmt::format("grasp task: grasp_settle_s must be >= 0 (got {})", grasp_settle_s));
  RequirePositive(search_timeout_s, "search_timeout_s");
  RequirePositive(backoff_timeout_s, "backoff_timeout_s");
  if (recovery_attempts < 0 || recovery_attempts > 20)
    throw InputError(fmt::format("grasp task: recovery_attempts must be in [0, 20] (got {})",
                                 recovery_attempts));
  if (recovery_scenes < 1 || recovery_scenes > 100)
    throw InputError(
        fmt::format("grasp task: recovery_scenes must be in [1, 100] (got {})", recovery_scenes));
  if (retry_scene_frames < 1 || retry_scene_frames > 30)
    throw InputError(fmt::format("grasp task: retry_scene_frames must be in [1, 30] (got {})",
                                 retry_scene_frames));
  if (plan_attempts < 1 || plan_attempts > 100)
    throw InputError(
        fmt::format("grasp task: plan_attempts must be in [1, 100] (got {})", plan_attempts));
  if (!std::isfinite(search_after_s))
    throw InputError(
        fmt::format("grasp task: search_after_s must be finite (got {})", search_after_s));
  if (!search_joints.empty() && search_poses.size() % search_joints.size() != 0)
    throw InputError(
        fmt::format("grasp task: search_poses has {} values, not a multiple of the "
                    "{} search_joints",
                    search_poses.size(), search_joints.size()));
  for (double v : search_poses)
    if (!std::isfinite(v)) throw InputError(fmt::format("grasp task: search_poses holds {}", v));
  if (!std::isfinite(progress_step) || progress_step <= 0.0 || progress_step > 1.0)
    throw InputError(
        fmt::format("grasp task: progress_step must be in (0, 1] (got {})", progress_step));
}

GraspTask::GraspTask(GraspTaskParams params, GraspTaskOutputs& outputs, LiftFunction lift,
                     AimFunction aim, ConfigurationFunction configuration)
    : params_(std::move(params)),
      out_(outputs),
      lift_(std::move(lift)),
      aim_(std::move(aim)),
      configuration_(std::move(configuration)) {
  params_.Validate();
  if (!lift_) throw InputError("grasp task: no lift function");
}

double GraspTask::Seconds(std::chrono::nanoseconds since, std::chrono::nanoseconds now) const {
  return std::chrono::duration<double>(now - since).count();
}

double GraspTask::TimeoutOf(TaskPhase phase) const {
  switch (phase) {
    case TaskPhase::kWaitingForScene:
      return params_.scene_timeout_s;
    case TaskPhase::kSearching:
    case TaskPhase::kLooking:
      return params_.search_timeout_s;
    case TaskPhase::kPlanning:
      return params_.planning_timeout_s;
    case TaskPhase::kApproaching:
      return params_.approach_timeout_s;
    case TaskPhase::kBackingOff:
      return params_.backoff_timeout_s;
    case TaskPhase::kClosing:
      return params_.close_timeout_s;
    case TaskPhase::kLifting:
      return params_.lift_timeout_s;
    default:
      return 0.0;  // no timeout
  }
}

void GraspTask::Enter(TaskPhase phase, std::chrono::nanoseconds now, std::string message) {
  summary_.phase = phase;
  summary_.message = std::move(message);
  summary_.progress = 0.0;
  published_progress_ = 0.0;
  phase_start_ = now;
  out_.PublishStatus(summary_);
}

void GraspTask::Fail(std::string reason, std::chrono::nanoseconds now) {
  summary_.failure = reason;
  Enter(TaskPhase::kFailed, now, std::move(reason));
}

void GraspTask::Start(std::chrono::nanoseconds now) {
  const std::string target = summary_.target;
  summary_ = TaskSummary{};
  summary_.target = target;
  joints_.clear();
  search_id_ = 0;
  look_id_ = 0;
  plan_attempt_ = 0;
  backoff_id_ = 0;
  backoff_back_.clear();
  failed_grasps_.clear();
  stop_failure_.clear();
  recovering_ = false;
  choices_.clear();
  choice_ = 0;
  fresh_scenes_ = 0;
  empty_hand_since_ = std::chrono::nanoseconds(-1);
  Enter(TaskPhase::kWaitingForScene, now, "waiting for perception/scene");
  MaybeRequestPlan(now);
}

void GraspTask::OnScene(const std::string& target, std::chrono::nanoseconds now,
                        const std::optional<Eigen::Vector3d>& target_position) {
  summary_.target = target;
  scene_ = true;
  target_position_ = target_position;
  if (summary_.phase == TaskPhase::kWaitingForScene) ++fresh_scenes_;
  if (summary_.phase == TaskPhase::kLooking) return;  // the scene after the look is what counts
  if (summary_.phase == TaskPhase::kSearching) {
    out_.SendExecuteCancel(search_id_);
    Enter(TaskPhase::kWaitingForScene, now,
          fmt::format("the search found {}", target.empty() ? "the target" : target));
  }
  if (target_position && MaybeLook(*target_position, now)) return;
  MaybeRequestPlan(now);
}

bool GraspTask::MaybeLook(const Eigen::Vector3d& target, std::chrono::nanoseconds now, bool again) {
  const std::size_t n = params_.search_joints.size();
  if (summary_.phase != TaskPhase::kWaitingForScene || !aim_ ||
      (!again && (look_id_ != 0 || plan_attempt_ > 0)) || !peers_ready_ ||
      params_.look_min_error <= 0.0 || n == 0 || head_.size() != n)
    return false;
  std::vector<double> pose;
  double error = 0.0;
  if (!aim_(target, pose, error) || pose.size() != n || error <= params_.look_min_error)
    return false;
  ExecuteCommand c;
  c.id = look_id_ = next_id_++;
  c.eef = "head";
  c.joints = params_.search_joints;
  c.waypoints = head_;
  c.waypoints.insert(c.waypoints.end(), pose.begin(), pose.end());
  Enter(TaskPhase::kLooking, now,
        fmt::format("looking at {} ({:.2f} rad from the image centre) before planning",
                    summary_.target.empty() ? "the target" : summary_.target, error));
  out_.SendExecute(c);
  return true;
}

void GraspTask::OnLookStatus(const ExecReply& reply, std::chrono::nanoseconds now) {
  if (reply.state != ExecState::kSucceeded && reply.state != ExecState::kFailed &&
      reply.state != ExecState::kStopped)
    return;
  // Looked (or could not): plan on the next scene, seen from where the head is now.
  scene_ = false;
  Enter(TaskPhase::kWaitingForScene, now,
        reply.state == ExecState::kSucceeded
            ? std::string("looked at the target: waiting for the scene")
            : fmt::format("the look at the target {}: {}; waiting for the scene",
                          reply.state == ExecState::kFailed ? "failed" : "stopped", reply.reason));
}

void GraspTask::OnHeadPosition(const std::vector<double>& position) {
  if (position.size() == params_.search_joints.size()) head_ = position;
}

void GraspTask::MaybeSearch(std::chrono::nanoseconds now) {
  const std::size_t n = params_.search_joints.size();
  if (summary_.phase != TaskPhase::kWaitingForScene || scene_ || !peers_ready_ || search_id_ != 0 ||
      params_.search_after_s <= 0.0 || n == 0 || params_.search_poses.empty() ||
      head_.size() != n || Seconds(phase_start_, now) < params_.search_after_s)
    return;
  ExecuteCommand c;
  c.id = search_id_ = next_id_++;
  c.eef = "head";
  c.joints = params_.search_joints;
  c.waypoints = head_;
  c.waypoints.insert(c.waypoints.end(), params_.search_poses.begin(), params_.search_poses.end());
  Enter(TaskPhase::kSearching, now,
        fmt::format("the target is not in view: searching {} head poses",
                    params_.search_poses.size() / n));
  out_.SendExecute(c);
}

void GraspTask::OnSearchStatus(const ExecReply& reply, std::chrono::nanoseconds now) {
  const std::size_t poses = params_.search_poses.size() / params_.search_joints.size();
  if (recovering_ && reply.state != ExecState::kRunning && reply.state != ExecState::kPaused) {
    // Without the execution's reason (logged there): a "stalled" in it would reclassify the run.
    FailRecovery(reply.state == ExecState::kSucceeded
                     ? fmt::format("not perceived again: the head searched {} poses", poses)
                     : std::string("not perceived again: the head's search did not complete"),
                 now);
    return;
  }
  if (reply.state == ExecState::kSucceeded) {
    Fail(fmt::format("target not seen: the head searched {} poses and never saw {}", poses,
                     summary_.target.empty() ? "the target" : summary_.target),
         now);
  } else if (reply.state == ExecState::kFailed || reply.state == ExecState::kStopped) {
    Fail(fmt::format("target not seen: the head's search {}: {}",
                     reply.state == ExecState::kFailed ? "failed" : "stopped",
                     reply.reason.empty() ? "no reason given" : reply.reason),
         now);
  }
}

void GraspTask::SetPeersReady(bool ready, std::chrono::nanoseconds now) {
  peers_ready_ = ready;
  if (scene_ && target_position_ && MaybeLook(*target_position_, now)) return;
  MaybeRequestPlan(now);
}

void GraspTask::MaybeRequestPlan(std::chrono::nanoseconds now) {
  if (summary_.phase != TaskPhase::kWaitingForScene || !scene_ || !peers_ready_) return;
  if (recovering_ && (fresh_scenes_ < params_.recovery_scenes || choice_ >= choices_.size()))
    return;
  // A retry never looks again (MaybeLook), so its fresh scenes come from a head at rest.
  const bool retry = !recovering_ && plan_attempt_ > 0;
  if (retry && fresh_scenes_ < params_.retry_scene_frames) return;
  PlanCommand c;
  c.scene_frames = retry ? params_.retry_scene_frames : 1;
  c.id = plan_id_ = next_id_++;
  c.eef = recovering_ ? choices_[choice_].eef : params_.eef;
  c.grasp = recovering_ ? choices_[choice_].grasp : std::string();
  c.timeout_s = params_.plan_timeout_s;
  c.seed = params_.seed + static_cast<std::uint64_t>(plan_attempt_);
  ++plan_attempt_;
  Enter(TaskPhase::kPlanning, now,
        fmt::format("plan request {} (eef {}{}, target {})", c.id, c.eef,
                    c.grasp.empty() ? "" : " grasp " + c.grasp,
                    summary_.target.empty() ? "?" : summary_.target));
  out_.SendPlanRequest(c);
}

void GraspTask::OnPlanResult(const PlanReply& reply, std::chrono::nanoseconds now) {
  if (summary_.phase != TaskPhase::kPlanning || reply.id != plan_id_) return;
  summary_.planning_ms = reply.planning_ms;
  summary_.smoothing_ms = reply.smoothing_ms;
  summary_.plan_total_ms = reply.total_ms;
  if (!reply.success) {
    OnPlanFailed(reply.reason.empty() ? "no reason given" : reply.reason, now);
    return;
  }
  const std::size_t n = reply.joints.size();
  if (n == 0 || reply.waypoints.empty() || reply.waypoints.size() % n != 0) {
    Fail(fmt::format("plan failed: malformed path ({} values for {} joints)",
                     reply.waypoints.size(), n),
         now);
    return;
  }
  if (reply.eef.empty()) {
    Fail("plan failed: the result names no end effector", now);
    return;
  }
  if (recovering_ && std::find(failed_grasps_.begin(), failed_grasps_.end(),
                               GraspChoice{reply.eef, reply.grasp}) != failed_grasps_.end()) {
    NextRecoveryChoice(fmt::format("the planner chose the failed grasp {} again", reply.grasp),
                       now);
    return;
  }
  StartApproach(reply, now);
}

void GraspTask::OnPlanFailed(const std::string& reason, std::chrono::nanoseconds now) {
  if (recovering_) {
    NextRecoveryChoice(reason, now);
    return;
  }
  if (plan_attempt_ < params_.plan_attempts) {
    // Re-perceive: the next scene (a new localisation of the target and the obstacles) is
    // planned on with another seed.
    summary_.retries.push_back("planning: " + reason);
    scene_ = false;
    fresh_scenes_ = 0;
    Enter(
        TaskPhase::kWaitingForScene, now,
        fmt::format("retry {} of {}: plan failed ({}); re-perceiving, averaging {} scenes",
                    plan_attempt_, params_.plan_attempts - 1, reason, params_.retry_scene_frames));
    return;
  }
  Fail(fmt::format("plan failed: {}", reason), now);
}

void GraspTask::StartApproach(const PlanReply& reply, std::chrono::nanoseconds now) {
  const std::size_t n = reply.joints.size();
  summary_.eef = reply.eef;
  summary_.grasp = reply.grasp;
  joints_ = reply.joints;
  approach_waypoints_ = reply.waypoints;
  approach_segment_ = 0;
  approach_progress_ = 0.0;
  ExecuteCommand c;
  c.id = execute_id_ = next_id_++;
  c.eef = reply.eef;
  c.grasp = reply.grasp;
  c.joints = reply.joints;
  c.waypoints = reply.waypoints;
  c.visual_correction = params_.visual_correction;
  c.compliance = params_.compliance;
  c.planned_target = reply.target;
  const std::string what =
      fmt::format("eef {} grasp {}: executing {} waypoints{}", c.eef, c.grasp,
                  c.waypoints.size() / n, c.visual_correction ? " with visual correction" : "");
  if (recovering_) {
    recovering_ = false;
    EnterRecovery(TaskPhase::kApproaching, "re-planned: " + what, now);
  } else {
    Enter(TaskPhase::kApproaching, now, what);
  }
  out_.SendExecute(c);
}

void GraspTask::OnExecutionStatus(const ExecReply& reply, std::chrono::nanoseconds now) {
  if (summary_.phase == TaskPhase::kSearching) {
    if (reply.id == search_id_) OnSearchStatus(reply, now);
    return;
  }
  if (summary_.phase == TaskPhase::kLooking) {
    if (reply.id == look_id_) OnLookStatus(reply, now);
    return;
  }
  if (summary_.phase == TaskPhase::kBackingOff) {
    if (reply.id == backoff_id_) OnBackoffStatus(reply, now);
    return;
  }
  const bool approaching = summary_.phase == TaskPhase::kApproaching;
  const bool lifting = summary_.phase == TaskPhase::kLifting;
  if ((!approaching && !lifting) || reply.id != execute_id_) return;
  const char* what = approaching ? "approach" : "lift";
  switch (reply.state) {
    case ExecState::kSucceeded: {
      if (approaching) {
        summary_.approach_s = Seconds(phase_start_, now);
        HandCloseCommand c;
        c.id = hand_id_ = next_id_++;
        c.eef = summary_.eef;
        empty_hand_since_ = std::chrono::nanoseconds(-1);
        Enter(TaskPhase::kClosing, now, fmt::format("closing hand {}", c.eef));
        out_.SendHandClose(c);
      } else {
        summary_.lift_s = Seconds(phase_start_, now);
        Enter(TaskPhase::kSucceeded, now,
              fmt::format("eef {} grasp {} lifted {}: planning {:.1f} ms, approach {:.2f} s, "
                          "lift {:.2f} s",
                          summary_.eef, summary_.grasp, summary_.target, summary_.planning_ms,
                          summary_.approach_s, summary_.lift_s));
      }
      return;
    }
    case ExecState::kFailed:
    case ExecState::kStopped:
      if (approaching && MaybeRecover(reply, now)) return;
      Fail(fmt::format("{} {}: {}", what, reply.state == ExecState::kFailed ? "failed" : "stopped",
                       reply.reason.empty() ? "no reason given" : reply.reason),
           now);
      return;
    case ExecState::kIdle:
    case ExecState::kRunning:
    case ExecState::kPaused:
      OnPathProgress(reply, approaching);
      return;
  }
}

void GraspTask::OnPathProgress(const ExecReply& reply, bool approaching) {
  summary_.progress = reply.progress;
  if (approaching) {
    approach_segment_ = std::max(approach_segment_, reply.segment);
    approach_progress_ = std::max(approach_progress_, reply.progress);
  }
  if (reply.progress < published_progress_ + params_.progress_step) return;
  published_progress_ = reply.progress;
  summary_.message = fmt::format("eef {} grasp {}: {} {:.0f} %{}", summary_.eef, summary_.grasp,
                                 approaching ? "approach" : "lift", 100.0 * reply.progress,
                                 reply.state == ExecState::kPaused ? " (paused)" : "");
  out_.PublishStatus(summary_);
}

void GraspTask::OnHandState(const HandReply& reply, std::chrono::nanoseconds now) {
  if (reply.eef != summary_.eef) return;
  if (summary_.phase == TaskPhase::kLifting) {
    if (reply.grasped_object.empty()) {
      out_.SendExecuteCancel(execute_id_);
      Fail(fmt::format("lift: hand {} dropped {}", reply.eef, summary_.target), now);
    }
    return;
  }
  if (summary_.phase != TaskPhase::kClosing || reply.last_command_id != hand_id_) return;
  if (!reply.grasped_object.empty()) {
    if (!summary_.target.empty() && reply.grasped_object != summary_.target) {
      Fail(fmt::format("grasp not taken: hand {} holds '{}', not the target '{}'", reply.eef,
                       reply.grasped_object, summary_.target),
           now);
      return;
    }
    StartLift(now);
    return;
  }
  if (!reply.closed) return;  // still closing
  if (empty_hand_since_.count() < 0) empty_hand_since_ = now;
  if (Seconds(empty_hand_since_, now) >= params_.grasp_settle_s)
    Fail(fmt::format("grasp not taken: hand {} closed on nothing", reply.eef), now);
}

void GraspTask::StartLift(std::chrono::nanoseconds now) {
  LiftQuery q;
  q.eef = summary_.eef;
  q.joints = joints_;
  ExecuteCommand c;
  std::string reason;
  LiftPath path;
  if (!lift_(q, path, reason)) {
    Fail(fmt::format("lift: {}", reason), now);
    return;
  }
  c.joints = path.joints.empty() ? joints_ : std::move(path.joints);
  c.waypoints = std::move(path.waypoints);
  if (c.waypoints.empty() || c.waypoints.size() % c.joints.size() != 0) {
    Fail(fmt::format("lift: malformed lift path ({} values for {} joints)", c.waypoints.size(),
                     c.joints.size()),
         now);
    return;
  }
  c.id = execute_id_ = next_id_++;
  c.eef = summary_.eef;
  c.visual_correction = false;
  c.compliance = params_.compliance;
  Enter(TaskPhase::kLifting, now,
        fmt::format("hand {} holds {}: lifting ({} waypoints{})", c.eef, summary_.target,
                    c.waypoints.size() / c.joints.size(),
                    c.joints.size() != joints_.size() ? ", with the hip" : ""));
  out_.SendExecute(c);
}

void GraspTask::Tick(std::chrono::nanoseconds now) {
  MaybeSearch(now);
  const TaskPhase phase = summary_.phase;
  if (phase == TaskPhase::kIdle || IsFinal(phase)) return;
  // A hand that reports "closed, empty" only once must still fail after the settle time.
  if (phase == TaskPhase::kClosing && empty_hand_since_.count() >= 0 &&
      Seconds(empty_hand_since_, now) >= params_.grasp_settle_s) {
    Fail(fmt::format("grasp not taken: hand {} closed on nothing", summary_.eef), now);
    return;
  }
  const double limit = TimeoutOf(phase);
  if (Seconds(phase_start_, now) < limit) return;
  if (phase == TaskPhase::kPlanning) out_.SendPlanCancel(plan_id_);
  if (phase == TaskPhase::kApproaching || phase == TaskPhase::kLifting)
    out_.SendExecuteCancel(execute_id_);
  if (phase == TaskPhase::kSearching) out_.SendExecuteCancel(search_id_);
  if (phase == TaskPhase::kLooking) out_.SendExecuteCancel(look_id_);
  if (phase == TaskPhase::kBackingOff) out_.SendExecuteCancel(backoff_id_);
  if (phase == TaskPhase::kBackingOff) {
    FailRecovery(fmt::format("timeout: backing_off took longer than {} s", limit), now);
    return;
  }
  if (recovering_ && (phase == TaskPhase::kWaitingForScene || phase == TaskPhase::kSearching ||
                      phase == TaskPhase::kLooking)) {
    // Not "waiting_for_scene": the run keeps the class of its stop (ambidex bench grasp).
    FailRecovery(
        fmt::format("not perceived again within {} s ({})", limit,
                    phase == TaskPhase::kWaitingForScene ? "no scene came" : ToString(phase)),
        now);
    return;
  }
  std::string detail;
  if (phase == TaskPhase::kWaitingForScene)
    detail = !scene_ ? " (no perception/scene)" : " (planning, execution or the hand not found)";
  Fail(fmt::format("timeout: {} took longer than {} s{}", ToString(phase), limit, detail), now);
}

bool GraspTask::MaybeRecover(const ExecReply& reply, std::chrono::nanoseconds now) {
  const bool stopped = reply.state == ExecState::kStopped;
  const std::optional<StopCause> cause = ClassifyApproachStop(stopped, reply.reason);
  if (!cause || params_.recovery_attempts == 0) return false;
  stop_failure_ = fmt::format("approach {}: {}", stopped ? "stopped" : "failed", reply.reason);
  const int done = static_cast<int>(summary_.recoveries.size());
  if (done >= params_.recovery_attempts) {
    Fail(fmt::format("{} (after {} recovery attempts)", stop_failure_, done), now);
    return true;
  }
  RecoveryRecord r;
  r.attempt = done + 1;
  r.cause = *cause;
  r.detail = reply.reason;
  r.eef = summary_.eef;
  r.grasp = summary_.grasp;
  r.progress = std::max(approach_progress_, reply.progress);
  summary_.recoveries.push_back(r);
  failed_grasps_.push_back({r.eef, r.grasp});
  const std::size_t n = joints_.size();
  std::vector<double> current;
  if (!configuration_ || !configuration_(joints_, current)) current.clear();
  Backoff backoff = MakeBackoff(current, approach_waypoints_, n,
                                std::max<std::size_t>(approach_segment_, reply.segment));
  backoff_back_ = std::move(backoff.back);
  EnterRecovery(TaskPhase::kBackingOff,
                fmt::format("backing off: to the last waypoint passed, then {} back",
                            backoff_back_.size() / n),
                now);
  SendBackoff(std::move(backoff.retreat));
  return true;
}

void GraspTask::SendBackoff(std::vector<double> waypoints) {
  ExecuteCommand c;
  c.id = backoff_id_ = execute_id_ = next_id_++;
  c.eef = summary_.eef;
  c.joints = joints_;
  c.waypoints = std::move(waypoints);
  c.visual_correction = false;
  c.compliance = false;
  out_.SendExecute(c);
}

void GraspTask::OnBackoffStatus(const ExecReply& reply, std::chrono::nanoseconds now) {
  if (reply.state == ExecState::kFailed || reply.state == ExecState::kStopped) {
    FailRecovery(
        fmt::format("back-off {}: {}", reply.state == ExecState::kFailed ? "failed" : "stopped",
                    reply.reason),
        now);
    return;
  }
  if (reply.state != ExecState::kSucceeded) return;
  if (!backoff_back_.empty()) {  // retreated: the way back is a request of its own
    summary_.recoveries.back().outcome = "retreated; backing off to the approach's start";
    SendBackoff(std::exchange(backoff_back_, {}));
    return;
  }
  choices_ = RecoveryChoices(grasps_, failed_grasps_, params_.eef);
  choice_ = 0;
  if (choices_.empty()) {
    NextRecoveryChoice("", now);
    return;
  }
  recovering_ = true;
  scene_ = false;
  fresh_scenes_ = 0;
  search_id_ = 0;  // a target out of view after the back-off is searched for again
  EnterRecovery(TaskPhase::kWaitingForScene,
                fmt::format("backed off; re-perceiving, then {} plan choices without the failed "
                            "grasps",
                            choices_.size()),
                now);
  // The head may have followed the hand away from the target: look at it where it was seen.
  if (target_position_) MaybeLook(*target_position_, now, /*again=*/true);
}

void GraspTask::NextRecoveryChoice(const std::string& why, std::chrono::nanoseconds now) {
  if (choice_ < choices_.size()) ++choice_;
  if (choice_ >= choices_.size()) {
    FailRecovery(fmt::format("no other grasp could be planned ({} tried)", choices_.size()), now);
    return;
  }
  const GraspChoice& c = choices_[choice_];
  EnterRecovery(
      TaskPhase::kWaitingForScene,
      fmt::format("choice {} of {} did not plan ({}); planning eef {}{}", choice_, choices_.size(),
                  why, c.eef, c.grasp.empty() ? "" : " grasp " + c.grasp),
      now);
  MaybeRequestPlan(now);
}

void GraspTask::EnterRecovery(TaskPhase phase, std::string outcome, std::chrono::nanoseconds now) {
  RecoveryRecord& r = summary_.recoveries.back();
  r.outcome = std::move(outcome);
  Enter(phase, now, RecoveryStatus(r, params_.recovery_attempts));
}

void GraspTask::FailRecovery(std::string outcome, std::chrono::nanoseconds now) {
  recovering_ = false;
  summary_.recoveries.back().outcome = std::move(outcome);
  Fail(fmt::format("{} (recovery {}: {})", stop_failure_, summary_.recoveries.size(),
                   summary_.recoveries.back().outcome),
       now);
}

}  // namespace ambidex::grasp_task
