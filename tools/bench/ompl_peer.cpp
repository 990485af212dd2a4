#include "tools/bench/ompl_peer.hpp"

#include <chrono>
#include <cstdint>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "tools/bench/ompl_rrt.hpp"

namespace ambidex::bench {
namespace {

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

struct OmplPeer::Impl {
  explicit Impl(planning::StateSpace s) : space(std::move(s)) {}
  MbmRunParams params;
  planning::StateSpace space;
  std::unique_ptr<sphere_collision::SphereStateValidator> states;
  std::unique_ptr<collision::DiscreteMotionValidator> edges;
  std::unique_ptr<collision::DiscreteMotionValidator> fine_edges;
  std::unique_ptr<OmplRrtConnect> ompl;
};

std::uint64_t OmplPeer::ProcessSeed() {
  return OmplRrtConnect::ProcessSeed();
}

OmplPeer::OmplPeer(const MbmRobot& robot, MbmRunParams params, OmplEdges edges)
    : impl_(std::make_unique<Impl>(robot.Space())) {
  if (!(params.timeout_ms > 0.0)) throw InputError("bench mbm: --timeout-ms must be > 0");
  if (!(params.edge_spacing > 0.0)) throw InputError("bench mbm: edge spacing must be > 0");
  if (!(params.range > 0.0)) throw InputError("bench mbm: --range must be > 0");
  OmplRrtConnect::SeedProcess(params.seed);
  Impl& m = *impl_;
  m.params = params;
  m.states = robot.MakeValidator(std::make_shared<sphere_collision::SphereWorld>());
  m.edges = sphere_collision::MakeEdgeValidator(*m.states, params.edge_spacing);
  m.fine_edges = sphere_collision::MakeEdgeValidator(*m.states, 0.5 * params.edge_spacing);
  m.ompl = std::make_unique<OmplRrtConnect>(m.space, *m.states, *m.edges, params.range, edges);
}

OmplPeer::~OmplPeer() = default;

MbmRecord OmplPeer::Run(const MbmProblem& problem, std::size_t /*k*/) {
  Impl& m = *impl_;
  MbmRecord rec;
  rec.scene = problem.scene;
  rec.index = problem.index;
  rec.valid = problem.valid;
  if (!problem.valid) return rec;
  const std::size_t dim = m.space.dimension();
  if (problem.start.size() != dim || problem.goal.size() != dim) {
    throw InputError(fmt::format("{} #{}: {} joints in the problem, {} in the chain", problem.scene,
                                 problem.index, problem.start.size(), dim));
  }
  m.states->SetWorld(WorldOf(problem));
  m.states->ResetCounters();

  const auto ptc = planning::TerminationCondition::AfterMs(m.params.timeout_ms);
  const std::vector<std::vector<double>> goals{problem.goal};
  while (true) {
    OmplPlan plan = m.ompl->Plan(problem.start, goals, ptc);
    rec.planning_ms += plan.planning_ms;
    rec.status = plan.status;
    if (plan.status != planning::PlannerStatus::kExactSolution) {
      if (plan.status == planning::PlannerStatus::kCancelled)
        rec.status = planning::PlannerStatus::kTimeout;
      break;
    }
    rec.raw_length = planning::PathLength(m.space, plan.path);
    const auto ts = std::chrono::steady_clock::now();
    planning::Path out = std::move(plan.path);
    m.ompl->Simplify(out);
    bool fine = true;
    for (std::size_t w = 1; fine && w < out.size(); ++w)
      fine = m.fine_edges->IsValid(out[w - 1], out[w]);
    rec.simplify_ms += MsSince(ts);
    if (fine) {
      rec.length = planning::PathLength(m.space, out);
      rec.solved = true;
      rec.path = std::move(out);
      break;
    }
    ++rec.rejected_paths;
    if (ptc()) {
      rec.status = planning::PlannerStatus::kTimeout;
      break;
    }
  }
  rec.total_ms = rec.planning_ms + rec.simplify_ms;
  rec.state_checks = m.states->state_checks();
  return rec;
}

}  // namespace ambidex::bench
