#include "components/motion_planning/goal_shortcut.hpp"

#include "framework/common/check.hpp"

namespace ambidex::planning {

GoalShortcutResult ShortcutToGoalPose(const StateSpace& space, MotionChecker& motion, IkSolver& ik,
                                      const Eigen::Isometry3d& goal, Path& path,
                                      std::vector<double>& scratch,
                                      const TerminationCondition& ptc) {
  const std::size_t dim = space.dimension();
  AMBIDEX_THROW_UNLESS(path.dimension() == dim && scratch.size() == dim, InputError,
                       "ShortcutToGoalPose: path dimension {} / scratch {} differ from the space's "
                       "{}",
                       path.dimension(), scratch.size(), dim);
  AMBIDEX_THROW_UNLESS(static_cast<std::size_t>(ik.chain().size()) == dim, InputError,
                       "ShortcutToGoalPose: the IK chain has {} joints, the space {}",
                       ik.chain().size(), dim);
  GoalShortcutResult result;
  result.length = PathLength(space, path);
  if (path.size() < 2) return result;
  // Waypoint by waypoint from the start (prefix = length of path[0..i]): the first valid
  // shortening wins, as an early seed cuts off the most of the path.
  const double best = result.length * (1.0 - 1e-9);
  double prefix = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (i > 0) prefix += space.Distance(path[i - 1], path[i]);
    if (prefix >= best || ptc()) break;
    ++result.ik_calls;
    const IkResult r = ik.SolveInto(goal, path[i], scratch, ptc);
    if (r.status != PlannerStatus::kExactSolution) continue;
    const double length = prefix + space.Distance(path[i], scratch);
    if (length >= best || !motion.IsValid(path[i], scratch)) continue;
    auto& data = path.mutable_data();
    data.resize((i + 1) * dim);  // shrinks: no allocation
    path.Append(scratch);        // within the old capacity
    result.moved = true;
    result.length = PathLength(space, path);
    break;
  }
  return result;
}

}  // namespace ambidex::planning
