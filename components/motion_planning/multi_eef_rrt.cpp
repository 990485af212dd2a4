#include "components/motion_planning/multi_eef_rrt.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <utility>

#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

#include "components/motion_planning/goal_shortcut.hpp"
#include "framework/common/check.hpp"

namespace ambidex::planning {

namespace {

StateSpace SpaceOf(const model::Chain& chain) {
  const auto& lo = chain.lower_limits();
  const auto& hi = chain.upper_limits();
  return StateSpace({lo.data(), lo.data() + lo.size()}, {hi.data(), hi.data() + hi.size()}, {},
                    chain.joint_names());
}

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

bool MultiEefRrt::ChooseNearerGoal(const StateSpace& space, EefTask& t, int& grasp,
                                   MultiEefResult& result, const TerminationCondition& ptc) {
  IkParams ik_params = params_.ik;
  ik_params.max_attempts = 1;  // descend from each waypoint only: the solution nearest it
  IkSolver ik(*t.chain, ik_params, t.state_checker.get());
  std::vector<double> scratch(space.dimension());
  bool moved = false;
  for (std::size_t g = 0; g < t.goals.size() && !ptc(); ++g) {
    const GoalShortcutResult c =
        ShortcutToGoalPose(space, *t.motion_checker, ik, t.goals[g], result.path, scratch, ptc);
    if (!c.moved) continue;
    moved = true;
    result.path_length = c.length;
    if (static_cast<int>(g) != grasp) result.grasp_changed = true;
    grasp = static_cast<int>(g);
  }
  if (moved) {
    result.goal_moved = true;
    result.grasp = t.grasp_names[static_cast<std::size_t>(grasp)];
  }
  return moved;
}

double MultiEefRrt::SmoothBeforeApproach(const StateSpace& space, ShortcutSmoother& smoother,
                                         MultiEefResult& result, const TerminationCondition& ptc) {
  // Smooth start -> pre-grasp, then put the approach line back behind it.
  const std::size_t n = result.path.dimension();
  const auto split = static_cast<std::ptrdiff_t>(static_cast<std::size_t>(result.pre_grasp) * n);
  std::vector<double>& all = result.path.mutable_data();
  const std::vector<double> line(all.begin() + split + static_cast<std::ptrdiff_t>(n), all.end());
  all.resize(static_cast<std::size_t>(split) + n);
  smoother.Smooth(result.path, ptc);
  result.pre_grasp = static_cast<int>(result.path.size()) - 1;
  all.insert(all.end(), line.begin(), line.end());
  return PathLength(space, result.path);
}

void MultiEefParams::Validate() const {
  rrt.Validate();
  ik.Validate();
  shortcut.Validate();
  AMBIDEX_THROW_UNLESS(threads >= 0, InputError, "MultiEefRrt: threads must be >= 0, got {}",
                       threads);
}

MultiEefRrt::MultiEefRrt(MultiEefParams params) : params_((params.Validate(), params)) {}

void MultiEefRrt::SetParams(MultiEefParams params) {
  params.Validate();
  params_ = std::move(params);
}

IkRrt& MultiEefRrt::PlannerFor(std::size_t i, EefTask& t, IkSolver& ik,
                               const IkRrtParams& rrt_params) {
  const StateSpace space = SpaceOf(*t.chain);
  std::unique_ptr<IkRrt>& planner = planners_[i];
  if (planner && planner->CanRebind(space, rrt_params)) {
    planner->Rebind(space, *t.state_checker, *t.motion_checker, ik, rrt_params);
  } else {
    planner = std::make_unique<IkRrt>(space, *t.state_checker, *t.motion_checker, ik, rrt_params);
  }
  return *planner;
}

void MultiEefRrt::Prepare(std::span<EefTask> tasks) {
  if (planners_.size() < tasks.size()) planners_.resize(tasks.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    EefTask& t = tasks[i];
    AMBIDEX_THROW_UNLESS(t.chain != nullptr && t.state_checker && t.motion_checker, InputError,
                         "MultiEefRrt::Prepare: end effector '{}' has no chain or checkers", t.eef);
    IkSolver ik(*t.chain, params_.ik, t.state_checker.get());
    // Solve rebinds the planner to its own task and IK solver before any use.
    PlannerFor(i, t, ik, params_.rrt).Prefault();
  }
}

MultiEefResult MultiEefRrt::Solve(std::span<EefTask> tasks, const TerminationCondition& ptc) {
  AMBIDEX_THROW_UNLESS(!tasks.empty(), InputError, "MultiEefRrt: no end effectors to plan for");
  for (const EefTask& t : tasks) {
    AMBIDEX_THROW_UNLESS(t.chain != nullptr, InputError,
                         "MultiEefRrt: end effector '{}' has no chain", t.eef);
    AMBIDEX_THROW_UNLESS(t.state_checker && t.motion_checker, InputError,
                         "MultiEefRrt: end effector '{}' has no state or motion checker", t.eef);
    AMBIDEX_THROW_UNLESS(!t.goals.empty(), InputError,
                         "MultiEefRrt: end effector '{}' has no grasps", t.eef);
    AMBIDEX_THROW_UNLESS(t.goals.size() == t.grasp_names.size(), InputError,
                         "MultiEefRrt: end effector '{}' has {} goals but {} grasp names", t.eef,
                         t.goals.size(), t.grasp_names.size());
    AMBIDEX_THROW_UNLESS(t.start.size() == static_cast<std::size_t>(t.chain->size()), InputError,
                         "MultiEefRrt: end effector '{}': start has {} joints, the chain {}", t.eef,
                         t.start.size(), t.chain->size());
    AMBIDEX_THROW_UNLESS(!t.approach || !(params_.goal_shortcut || params_.goal_choice), InputError,
                         "MultiEefRrt: end effector '{}' has an approach line, which goal_shortcut "
                         "and goal_choice would cut off (approach distance 0 to use them)",
                         t.eef);
  }
  const auto t0 = std::chrono::steady_clock::now();
  MultiEefResult result;
  result.tasks.resize(tasks.size());
  // A task that TBB never starts (the group was cancelled by a winner) stays "cancelled".
  for (IkPlanResult& r : result.tasks)
    r.status = PlannerStatus::kCancelled;
  // The race: by default decided by work (WorkRace: the fewest extend steps wins, the same on
  // any number of threads); with race_by_work off, by wall time (the first to finish cancels the
  // others, a shared token plus task_group_context cancellation for tasks not started yet).
  CancelToken abort;  // an exception in one task, or the wall-clock race's winner
  const WorkRace work_race(static_cast<int>(tasks.size()));
  const TerminationCondition base_ptc = ptc | TerminationCondition::Cancelled(abort);
  std::atomic<int> first{-1};
  tbb::task_group_context context;
  std::vector<std::exception_ptr> errors(tasks.size());
  if (planners_.size() < tasks.size()) planners_.resize(tasks.size());

  // Per task: its race lane, IK solver and whether its query still runs.
  std::vector<TerminationCondition> task_ptcs(tasks.size());
  std::vector<std::unique_ptr<IkSolver>> iks(tasks.size());
  std::vector<char> running(tasks.size(), 0);
  const auto guarded = [&](std::size_t i, auto&& body) {
    try {
      body();
    } catch (...) {
      errors[i] = std::current_exception();
      running[i] = 0;
      abort.Cancel();
    }
  };
  const auto begin_task = [&](std::size_t i) {
    EefTask& t = tasks[i];
    task_ptcs[i] = params_.race_by_work
                       ? base_ptc | TerminationCondition::Lane(work_race, static_cast<int>(i))
                       : base_ptc;
    IkParams ik_params = params_.ik;
    ik_params.seed = params_.seed + i;
    // With an approach, the IK accepts only solutions whose approach line is valid.
    StateChecker* validity = t.approach ? t.approach.get() : t.state_checker.get();
    iks[i] = std::make_unique<IkSolver>(*t.chain, ik_params, validity);
    IkRrtParams rrt_params = params_.rrt;
    rrt_params.seed = params_.seed + i;
    IkRrt& planner = PlannerFor(i, t, *iks[i], rrt_params);
    planner.set_approach(t.approach.get());
    planner.Begin(t.start, t.goals);
    running[i] = 1;
  };
  const auto run_slice = [&](std::size_t i, std::uint64_t pause_at) {
    if (context.is_group_execution_cancelled()) {
      running[i] = 0;  // never started: another task won the wall-clock race
      return;
    }
    IkRrt& planner = *planners_[i];
    if (!planner.Resume(task_ptcs[i], pause_at)) return;
    running[i] = 0;
    result.tasks[i] = planner.TakeResult();
    if (result.tasks[i].status != PlannerStatus::kExactSolution) return;
    if (params_.race_by_work) {
      work_race.Finish(static_cast<int>(i), task_ptcs[i].lane_checks());
    } else if (int none = -1; first.compare_exchange_strong(none, static_cast<int>(i))) {
      abort.Cancel();
      context.cancel_group_execution();
    }
  };

  // The work race runs in slices of doubling work (IkRrt::Resume), every task one slice per
  // round, so that on fewer threads than tasks a task that cannot win is cut once it has done
  // the winner's work, instead of spending its whole budget before the winner starts. The result
  // is that of one unsliced race. The wall-clock race runs in one round.
  constexpr std::uint64_t kFirstSlice = 128;
  tbb::task_arena arena(params_.threads > 0 ? params_.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    for (std::size_t i = 0; i < tasks.size(); ++i)
      guarded(i, [&] { begin_task(i); });
    for (std::uint64_t slice = params_.race_by_work ? kFirstSlice : 0;;
         slice = std::min(slice * 2, std::uint64_t{1} << 62)) {
      tbb::task_group group(context);
      bool any = false;
      for (std::size_t i = 0; i < tasks.size(); ++i) {
        if (!running[i]) continue;
        any = true;
        group.run([&guarded, &run_slice, i, slice] { guarded(i, [&] { run_slice(i, slice); }); });
      }
      if (!any) break;
      group.wait();  // the status is not needed: winner and per-task results say everything
    }
  });
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  result.planning_ms = MsSince(t0);
  for (const IkPlanResult& r : result.tasks)
    result.ik_solutions += r.ik_solutions;

  const int w = params_.race_by_work ? work_race.winner() : first.load();
  if (params_.race_by_work) {
    // A beaten task may or may not have finished before the stop reached it (wall-clock
    // timing): report every beaten task the same way, so the result does not depend on it.
    for (std::size_t i = 0; i < result.tasks.size(); ++i) {
      if (static_cast<int>(i) != w && w >= 0) {
        result.tasks[i].status = PlannerStatus::kCancelled;
        result.tasks[i].path = Path(result.tasks[i].path.dimension());
      }
    }
  }
  if (w < 0) {
    if (const StopReason reason = ptc.Check(); reason != StopReason::kNone) {
      result.status = StatusOf(reason);
      return result;
    }
    bool all_no_ik = true;
    for (const IkPlanResult& r : result.tasks) {
      all_no_ik = all_no_ik && r.status == PlannerStatus::kNoIkSolution;
    }
    result.status = all_no_ik ? PlannerStatus::kNoIkSolution : result.tasks.front().status;
    return result;
  }
  EefTask& t = tasks[static_cast<std::size_t>(w)];
  IkPlanResult& win = result.tasks[static_cast<std::size_t>(w)];
  result.status = PlannerStatus::kExactSolution;
  result.eef_index = w;
  result.eef = t.eef;
  result.grasp = t.grasp_names[static_cast<std::size_t>(win.grasp)];
  result.joints = t.chain->joint_names();
  result.path = std::move(win.path);
  result.pre_grasp = win.pre_grasp;
  win.path = Path(result.path.dimension());
  const StateSpace space = SpaceOf(*t.chain);
  result.raw_path_length = PathLength(space, result.path);
  result.path_length = result.raw_path_length;
  if (params_.shortcut.cycles > 0) {
    const auto t1 = std::chrono::steady_clock::now();
    ShortcutParams sp = params_.shortcut;
    sp.seed = params_.seed + static_cast<std::uint64_t>(w);
    ShortcutSmoother smoother(space, *t.motion_checker, sp);
    result.path_length = result.pre_grasp < 0 ? smoother.Smooth(result.path, ptc).length
                                              : SmoothBeforeApproach(space, smoother, result, ptc);
    if (params_.goal_shortcut && !ptc()) {
      IkParams ik_params = params_.ik;
      ik_params.max_attempts = 1;  // descend from each waypoint only: the nearest solution
      ik_params.seed = sp.seed;
      IkSolver ik(*t.chain, ik_params, t.state_checker.get());
      std::vector<double> scratch(space.dimension());
      const GoalShortcutResult g = ShortcutToGoalPose(space, *t.motion_checker, ik,
                                                      t.goals[static_cast<std::size_t>(win.grasp)],
                                                      result.path, scratch, ptc);
      if (g.moved) {
        result.goal_moved = true;
        result.path_length = smoother.Smooth(result.path, ptc).length;
      }
    }
    if (params_.goal_choice && !ptc() && ChooseNearerGoal(space, t, win.grasp, result, ptc)) {
      result.path_length = smoother.Smooth(result.path, ptc).length;
    }
    result.smoothing_ms = MsSince(t1);
  }
  return result;
}

}  // namespace ambidex::planning
