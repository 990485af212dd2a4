#include "tools/bench/ik_goals.hpp"

#include <chrono>

#include "framework/common/error.hpp"

namespace ambidex::bench {

IkGoalSet MakeIkGoalSet(const planning::EefTask& task, const planning::IkParams& params,
                        const planning::TerminationCondition& ptc) {
  if (!task.chain || !task.state_checker)
    throw InputError("IK goal set: the task '" + task.eef + "' has no chain or state checker");
  const auto t0 = std::chrono::steady_clock::now();
  planning::IkSolver ik(*task.chain, params, task.state_checker.get());
  IkGoalSet out;
  for (std::size_t g = 0; g < task.goals.size() && !ptc(); ++g) {
    ++out.ik_calls;
    planning::IkResult r = ik.Solve(task.goals[g], task.start, ptc);
    if (r.status != planning::PlannerStatus::kExactSolution) continue;
    out.states.push_back(std::move(r.q));
    out.grasps.push_back(static_cast<int>(g));
  }
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace ambidex::bench
