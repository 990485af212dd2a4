#include "tools/bench/ompl_peer.hpp"

#include <chrono>
#include <cstdint>
#include <mutex>
#include <span>
#include <utility>

#include <fmt/format.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "framework/common/error.hpp"

namespace ambidex::bench {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

std::once_flag g_seed_once;
std::uint64_t g_process_seed = 0;

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

std::span<const double> ValuesOf(const ob::State* s, std::size_t dim) {
  return {s->as<ob::RealVectorStateSpace::StateType>()->values, dim};
}

/// OMPL's validity question answered by our state validator (one state check each).
class Checker final : public ob::StateValidityChecker {
 public:
  Checker(const ob::SpaceInformationPtr& si, collision::StateValidator& states)
      : ob::StateValidityChecker(si), states_(states), dim_(states.dof()) {}
  bool isValid(const ob::State* s) const override { return states_.IsValid(ValuesOf(s, dim_)); }

 private:
  collision::StateValidator& states_;
  std::size_t dim_;
};

/// OMPL's edge question answered by our DiscreteMotionValidator (same spacing, same coarse-to-fine
/// order as our planner). The lastValid variant, which RRTConnect and the two simplifier steps
/// used here do not call, walks the segment in order at the same spacing.
class Edges final : public ob::MotionValidator {
 public:
  Edges(const ob::SpaceInformationPtr& si, collision::StateValidator& states,
        collision::DiscreteMotionValidator& edges)
      : ob::MotionValidator(si), states_(states), edges_(edges), dim_(states.dof()) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = edges_.IsValid(ValuesOf(s1, dim_), ValuesOf(s2, dim_));
    if (ok) {
      ++valid_;
    } else {
      ++invalid_;
    }
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const std::size_t n = edges_.Steps(ValuesOf(s1, dim_), ValuesOf(s2, dim_));
    ob::State* q = si_->allocState();
    bool ok = true;
    std::size_t k = 1;
    for (; k <= n; ++k) {
      si_->getStateSpace()->interpolate(s1, s2, static_cast<double>(k) / static_cast<double>(n), q);
      if (!states_.IsValid(ValuesOf(q, dim_))) {
        ok = false;
        break;
      }
    }
    if (!ok) {
      last_valid.second = static_cast<double>(k - 1) / static_cast<double>(n);
      if (last_valid.first != nullptr) {
        si_->getStateSpace()->interpolate(s1, s2, last_valid.second, last_valid.first);
      }
      ++invalid_;
    } else {
      ++valid_;
    }
    si_->freeState(q);
    return ok;
  }

 private:
  collision::StateValidator& states_;
  collision::DiscreteMotionValidator& edges_;
  std::size_t dim_;
};

planning::Path ToPath(const og::PathGeometric& p, std::size_t dim) {
  planning::Path out(dim);
  out.Reserve(p.getStateCount());
  for (std::size_t i = 0; i < p.getStateCount(); ++i)
    out.Append(ValuesOf(p.getState(i), dim));
  return out;
}

}  // namespace

struct OmplPeer::Impl {
  explicit Impl(planning::StateSpace s) : space(std::move(s)) {}
  MbmRunParams params;
  planning::StateSpace space;
  std::unique_ptr<sphere_collision::SphereStateValidator> states;
  std::unique_ptr<collision::DiscreteMotionValidator> edges;
  std::unique_ptr<collision::DiscreteMotionValidator> fine_edges;
  std::shared_ptr<ob::RealVectorStateSpace> ompl_space;
  ob::SpaceInformationPtr si;
  std::shared_ptr<og::RRTConnect> planner;
  std::unique_ptr<og::PathSimplifier> simplifier;
};

std::uint64_t OmplPeer::ProcessSeed() {
  return g_process_seed;
}

OmplPeer::OmplPeer(const MbmRobot& robot, MbmRunParams params)
    : impl_(std::make_unique<Impl>(robot.Space())) {
  if (!(params.timeout_ms > 0.0)) throw InputError("bench mbm: --timeout-ms must be > 0");
  if (!(params.edge_spacing > 0.0)) throw InputError("bench mbm: edge spacing must be > 0");
  if (!(params.range > 0.0)) throw InputError("bench mbm: --range must be > 0");
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  std::call_once(g_seed_once, [&] {
    // OMPL ignores a zero seed; keep the low 32 bits, 0 becomes 1.
    auto s = static_cast<std::uint_fast32_t>(params.seed & 0xffffffffu);
    if (s == 0) s = 1;
    ompl::RNG::setSeed(s);
    g_process_seed = s;
  });
  Impl& m = *impl_;
  m.params = params;
  m.states = robot.MakeValidator(std::make_shared<sphere_collision::SphereWorld>());
  m.edges = sphere_collision::MakeEdgeValidator(*m.states, params.edge_spacing);
  m.fine_edges = sphere_collision::MakeEdgeValidator(*m.states, 0.5 * params.edge_spacing);

  const std::size_t dim = m.space.dimension();
  m.ompl_space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(dim));
  ob::RealVectorBounds bounds(static_cast<unsigned>(dim));
  for (std::size_t i = 0; i < dim; ++i) {
    bounds.setLow(static_cast<unsigned>(i), robot.chain->lower_limits()[i]);
    bounds.setHigh(static_cast<unsigned>(i), robot.chain->upper_limits()[i]);
  }
  m.ompl_space->setBounds(bounds);
  m.si = std::make_shared<ob::SpaceInformation>(m.ompl_space);
  m.si->setStateValidityChecker(std::make_shared<Checker>(m.si, *m.states));
  m.si->setMotionValidator(std::make_shared<Edges>(m.si, *m.states, *m.edges));
  m.si->setup();
  m.planner = std::make_shared<og::RRTConnect>(m.si);
  m.planner->setRange(params.range);
  m.simplifier = std::make_unique<og::PathSimplifier>(m.si);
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

  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double, std::milli>(m.params.timeout_ms));
  const ob::PlannerTerminationCondition ptc(
      [deadline] { return std::chrono::steady_clock::now() >= deadline; });
  while (true) {
    const auto tp = std::chrono::steady_clock::now();
    auto pdef = std::make_shared<ob::ProblemDefinition>(m.si);
    ob::ScopedState<ob::RealVectorStateSpace> start(m.ompl_space), goal(m.ompl_space);
    for (std::size_t i = 0; i < dim; ++i) {
      start[i] = problem.start[i];
      goal[i] = problem.goal[i];
    }
    pdef->setStartAndGoalStates(start, goal);
    m.planner->clear();
    m.planner->setProblemDefinition(pdef);
    if (!m.planner->isSetup()) m.planner->setup();
    const ob::PlannerStatus status = m.planner->solve(ptc);
    rec.planning_ms += MsSince(tp);
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      rec.status =
          status == ob::PlannerStatus::INVALID_START  ? planning::PlannerStatus::kInvalidStart
          : status == ob::PlannerStatus::INVALID_GOAL ? planning::PlannerStatus::kInvalidGoal
                                                      : planning::PlannerStatus::kTimeout;
      break;
    }
    rec.status = planning::PlannerStatus::kExactSolution;
    og::PathGeometric path(*pdef->getSolutionPath()->as<og::PathGeometric>());
    rec.raw_length = planning::PathLength(m.space, ToPath(path, dim));
    const auto ts = std::chrono::steady_clock::now();
    m.simplifier->reduceVertices(path);
    m.simplifier->shortcutPath(path);
    planning::Path out = ToPath(path, dim);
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
