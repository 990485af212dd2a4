// A third-party planner plugin, as an outside developer would write one: plugin "acme" with the
// planner "acme::via_point" (no component types). The planner is deliberately simple but real:
// the straight segment to a goal if it is free, else random via points q (uniform in the space)
// with both segments start-q and q-goal free, until the termination condition fires.
#include <cstdint>
#include <vector>

#include "components/motion_planning/random.hpp"
#include "framework/runtime/plugin/register.hpp"
#include "plugins/planners/planner.hpp"
#include "plugins/planners/register_planners.hpp"

namespace acme {

namespace ap = ambidex::planning;

class ViaPoint final : public ambidex::planners::Planner {
 public:
  static constexpr const char kName[] = "acme::via_point";
  static constexpr const char kDescription[] = "straight line, else one random via point";

  explicit ViaPoint(const ambidex::planners::PlannerSetup& setup)
      : setup_(setup), rng_(setup.seed), q_(setup.space ? setup.space->dimension() : 0) {
    setup_.Validate();
  }

  ambidex::planners::PlannerSolution Solve(ap::ConstState start,
                                           std::span<const std::vector<double>> goals,
                                           const ap::TerminationCondition& ptc) override {
    ambidex::planners::PlannerSolution out;
    if (goals.empty()) throw ambidex::InputError("acme::via_point: no goal");
    if (!setup_.states->IsValid(start)) {
      out.status = ap::PlannerStatus::kInvalidStart;
      return out;
    }
    std::vector<std::size_t> valid;
    for (std::size_t g = 0; g < goals.size(); ++g) {
      if (setup_.space->SatisfiesBounds(goals[g]) && setup_.states->IsValid(goals[g]))
        valid.push_back(g);
    }
    out.status = ap::PlannerStatus::kInvalidGoal;
    if (valid.empty()) return out;
    for (std::size_t g : valid) {
      ++out.iterations;
      if (setup_.motions->IsValid(start, goals[g])) return Done(out, start, {}, goals[g], g);
    }
    while (!ptc()) {
      ++out.iterations;
      setup_.space->SampleUniform(rng_, q_);
      if (!setup_.states->IsValid(q_) || !setup_.motions->IsValid(start, q_)) continue;
      for (std::size_t g : valid) {
        if (setup_.motions->IsValid(q_, goals[g])) return Done(out, start, q_, goals[g], g);
      }
    }
    out.status = ap::StatusOf(ptc.Check());
    return out;
  }

 private:
  static ambidex::planners::PlannerSolution& Done(ambidex::planners::PlannerSolution& out,
                                                  ap::ConstState start,
                                                  const std::vector<double>& via,
                                                  const std::vector<double>& goal, std::size_t g) {
    out.status = ap::PlannerStatus::kExactSolution;
    out.path = ap::Path(start.size());
    out.path.Append(start);
    if (!via.empty()) out.path.Append(via);
    out.path.Append(goal);
    out.goal = g;
    return out;
  }

  ambidex::planners::PlannerSetup setup_;
  ap::Rng rng_;
  std::vector<double> q_;
};

}  // namespace acme

AMBIDEX_REGISTER_PLUGIN(acme);
AMBIDEX_REGISTER_PLANNERS(acme::ViaPoint);
