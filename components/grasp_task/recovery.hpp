#pragma once
/// @file
/// The grasp task's recovery from an approach that stops short of its grasp (issue 12): which
/// stops it recovers from, the record of each attempt, the path that backs off along the
/// executed part of the approach, and the order in which the grasps that remain are planned.
///
/// Recovered stops are the execution's stall ("stalled: ...", FAILED) and its collision stop
/// ("collision force ...", STOPPED) during the approach; any other failure (a cancel, a lost
/// sensor stream, a rejected path) is not a property of the grasp and fails the task.
///
/// The order of the re-plan: first every hand that has no failed grasp, as one request each (the
/// planner picks among all of that hand's grasps); then the remaining grasps of the hands that
/// failed, one request per grasp, the grasps whose approach side differs most from a failed one
/// first (the angle between the TCP positions in the object frame: the rule's grasps put the TCP
/// on a line through the object's centre, and a roll of the same approach meets what the failed
/// one met).
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ambidex::grasp_task {

/// Why an approach stopped, for the stops the task recovers from.
enum class StopCause { kStall, kCollisionStop };
/// "stall", "collision_stop" (the failure classes of `ambidex bench grasp`).
const char* ToString(StopCause cause);

/// The cause of an approach that ended with `reason` (the execution status's reason; `stopped`:
/// STOPPED rather than FAILED); nullopt for a stop that is not recovered.
std::optional<StopCause> ClassifyApproachStop(bool stopped, const std::string& reason);

/// One grasp of the scene's target, as the task sees it.
struct GraspInfo {
  std::string name;
  Eigen::Vector3d tcp_in_object = Eigen::Vector3d::Zero();  ///< TCP position, object frame [m]
};
/// The grasps of one end effector on the target.
struct EefGrasps {
  std::string eef;
  std::vector<GraspInfo> grasps;
};

/// A plan request's goal: one end effector and one of its grasps, or "" for any of its grasps.
struct GraspChoice {
  std::string eef;
  std::string grasp;
  bool operator==(const GraspChoice&) const = default;
};

/// The re-plan requests after the grasps in `failed` failed, in the order above. `eef` is the
/// task's end-effector parameter ("any", or the one hand it may use). Empty when no grasp is
/// left. Without grasp lists (`grasps` empty) it is one request {eef, ""}: the planner's choice.
std::vector<GraspChoice> RecoveryChoices(const std::vector<EefGrasps>& grasps,
                                         const std::vector<GraspChoice>& failed,
                                         const std::string& eef);

/// The back-off along the executed part of an approach that stopped in `segment` (waypoints
/// row-major, n joints), as two paths that run as two execute requests:
/// - `retreat`: from `current` (the believed configuration of the path's joints; empty: none)
///   to waypoints[segment], the last waypoint the approach passed, where the hand was before
///   without a contact (the execution moves from where the arm is to a path's first point, so
///   `current` only makes that stretch part of the timed path; within 1e-9 it is left out);
/// - `back`: from waypoints[segment] through the waypoints before it to waypoints[0].
/// Two requests because the reactive layer releases a stop it latched (the contact is still
/// felt when the retreat starts) only when a new request starts: the second starts with the hand
/// free, so the re-planned approach does not inherit the stop.
struct Backoff {
  std::vector<double> retreat;
  std::vector<double> back;
};
/// @pre waypoints.size() is a multiple of n, n > 0; segment is clamped into the path.
Backoff MakeBackoff(const std::vector<double>& current, const std::vector<double>& waypoints,
                    std::size_t n, std::size_t segment);

/// One recovery attempt, as the summary records it.
struct RecoveryRecord {
  int attempt = 0;  ///< 1-based
  StopCause cause = StopCause::kStall;
  std::string detail;  ///< the execution's reason (the blocked joint, the force)
  std::string eef;     ///< the failed grasp
  std::string grasp;
  double progress = 0.0;  ///< of the approach when it stopped
  /// What came of it: "backing off", then "re-planning", "planned <eef> <grasp>", or why the
  /// attempt ended the task ("back-off failed: ...", "no other grasp could be planned").
  std::string outcome;
};

/// The status line of an attempt: "recovery <k> of <n>: <cause> of eef <eef> grasp <grasp> at
/// <p> % (<detail>): <outcome>" (the demo records the task statuses that start "recovery ").
std::string RecoveryStatus(const RecoveryRecord& record, int attempts);

}  // namespace ambidex::grasp_task
