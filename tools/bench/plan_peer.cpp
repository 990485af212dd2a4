#include "tools/bench/plan_peer.hpp"

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <utility>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "components/motion_planning/ik_rrt.hpp"
#include "components/motion_planning/ik_solver.hpp"
#include "framework/robotics/collision/discrete_motion_validator.hpp"
#include "tools/bench/ik_goals.hpp"
#include "tools/bench/ompl_rrt.hpp"

namespace ambidex::bench {
namespace {

planning::StateSpace SpaceOf(const model::Chain& chain) {
  const auto& lo = chain.lower_limits();
  const auto& hi = chain.upper_limits();
  return planning::StateSpace({lo.data(), lo.data() + lo.size()},
                              {hi.data(), hi.data() + hi.size()}, {}, chain.joint_names());
}

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

PlanPeerResult RunOmplPlanPeer(const planning::GraspPlanningProblem& problem,
                               const planning::GraspQuery& query) {
  query.Validate();
  OmplRrtConnect::SeedProcess(query.seed);
  std::vector<planning::EefTask> tasks = problem.MakeTasks();
  const auto ptc = planning::TerminationCondition::AfterMs(query.timeout_ms);

  // Setup (not timed): a space, an edge validator and an OMPL planner per task.
  const planning::IkRrtParams rrt_defaults;  // IK-RRT's range
  struct Lane {
    planning::StateSpace space;
    std::unique_ptr<collision::DiscreteMotionValidator> edges;
    std::unique_ptr<OmplRrtConnect> ompl;
    IkGoalSet goals;
  };
  std::vector<Lane> lanes;
  lanes.reserve(tasks.size());
  for (planning::EefTask& t : tasks) {
    Lane lane{SpaceOf(*t.chain), nullptr, nullptr, {}};
    lane.edges = std::make_unique<collision::DiscreteMotionValidator>(
        *t.state_checker,
        collision::DiscreteMotionValidatorParams{problem.params().edge_resolution});
    lane.ompl = std::make_unique<OmplRrtConnect>(lane.space, *t.state_checker, *lane.edges,
                                                 rrt_defaults.range);
    lanes.push_back(std::move(lane));
  }

  PlanPeerResult out;
  // The goal sets, with IK-RRT's solver settings and seeds (task i: seed + i).
  const auto t_ik = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    planning::IkParams ik;
    ik.seed = query.seed + i;
    lanes[i].goals = MakeIkGoalSet(tasks[i], ik, ptc);
    out.ik_solutions += static_cast<int>(lanes[i].goals.states.size());
  }
  out.ik_ms = MsSince(t_ik);
  if (out.ik_solutions == 0) {
    out.status = ptc() ? planning::StatusOf(ptc.Check()) : planning::PlannerStatus::kNoIkSolution;
    return out;
  }

  // The race: the first solution cancels the other lanes.
  const planning::CancelToken won;
  const planning::TerminationCondition race = ptc | planning::TerminationCondition::Cancelled(won);
  std::mutex mutex;
  int winner = -1;
  std::vector<OmplPlan> plans(tasks.size());
  const auto t_plan = std::chrono::steady_clock::now();
  double plan_ms = 0.0;
  tbb::task_arena arena(query.threads > 0 ? query.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, tasks.size(), [&](std::size_t i) {
      if (lanes[i].goals.states.empty() || race()) return;
      OmplPlan p = lanes[i].ompl->Plan(tasks[i].start, lanes[i].goals.states, race);
      const std::lock_guard<std::mutex> lock(mutex);
      if (p.status == planning::PlannerStatus::kExactSolution && winner < 0) {
        winner = static_cast<int>(i);
        plan_ms = MsSince(t_plan);
        won.Cancel();
      }
      plans[i] = std::move(p);
    });
  });
  if (winner < 0) {
    out.planning_ms = MsSince(t_plan);
    out.status = ptc() ? planning::StatusOf(ptc.Check()) : planning::PlannerStatus::kTimeout;
    for (const OmplPlan& p : plans) {
      if (p.status == planning::PlannerStatus::kInvalidStart) out.status = p.status;
    }
    return out;
  }
  const auto w = static_cast<std::size_t>(winner);
  out.planning_ms = plan_ms;
  out.status = planning::PlannerStatus::kExactSolution;
  out.eef = tasks[w].eef;
  out.grasp = lanes[w].goals.grasps[plans[w].goal];
  out.joints = tasks[w].chain->joint_names();
  out.path = std::move(plans[w].path);
  out.raw_path_length = planning::PathLength(lanes[w].space, out.path);
  const auto t_smooth = std::chrono::steady_clock::now();
  if (query.shortcuts > 0) lanes[w].ompl->Simplify(out.path);
  out.smoothing_ms = MsSince(t_smooth);
  out.path_length = planning::PathLength(lanes[w].space, out.path);
  return out;
}

}  // namespace ambidex::bench
