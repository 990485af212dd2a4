#include "tools/bench/ompl_rrt.hpp"

#include <chrono>
#include <cstdint>
#include <limits>
#include <mutex>
#include <utility>

#include <fmt/format.h>
#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalStates.h>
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

struct OmplRrtConnect::Impl {
  std::size_t dim = 0;
  std::shared_ptr<ob::RealVectorStateSpace> space;
  ob::SpaceInformationPtr si;
  std::shared_ptr<og::RRTConnect> planner;
  std::unique_ptr<og::PathSimplifier> simplifier;
};

std::uint64_t OmplRrtConnect::SeedProcess(std::uint64_t seed) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  std::call_once(g_seed_once, [&] {
    auto s = static_cast<std::uint_fast32_t>(seed & 0xffffffffu);
    if (s == 0) s = 1;
    ompl::RNG::setSeed(s);
    g_process_seed = s;
  });
  return g_process_seed;
}

std::uint64_t OmplRrtConnect::ProcessSeed() {
  return g_process_seed;
}

OmplRrtConnect::OmplRrtConnect(const planning::StateSpace& space, collision::StateValidator& states,
                               collision::DiscreteMotionValidator& edges, double range,
                               OmplEdges mode)
    : impl_(std::make_unique<Impl>()) {
  if (!(range > 0.0)) throw InputError(fmt::format("OMPL peer: range must be > 0, got {}", range));
  if (space.weighted()) throw InputError("OMPL peer: the state space must be unweighted");
  if (mode == OmplEdges::kOmplStates && edges.params().metric != collision::StepMetric::kL2) {
    throw InputError("OMPL peer: OMPL's motion validator steps in L2; the edge spacing is not L2");
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  Impl& m = *impl_;
  m.dim = space.dimension();
  m.space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(m.dim));
  ob::RealVectorBounds bounds(static_cast<unsigned>(m.dim));
  for (std::size_t i = 0; i < m.dim; ++i) {
    bounds.setLow(static_cast<unsigned>(i), space.lower()[i]);
    bounds.setHigh(static_cast<unsigned>(i), space.upper()[i]);
  }
  m.space->setBounds(bounds);
  m.si = std::make_shared<ob::SpaceInformation>(m.space);
  m.si->setStateValidityChecker(std::make_shared<Checker>(m.si, states));
  if (mode == OmplEdges::kOurs) {
    m.si->setMotionValidator(std::make_shared<Edges>(m.si, states, edges));
  } else {
    // OMPL's segment length is a fraction of the space's maximum extent (its L2 diameter here).
    m.si->setStateValidityCheckingResolution(edges.params().max_step / m.space->getMaximumExtent());
    m.si->setMotionValidator(std::make_shared<ob::DiscreteMotionValidator>(m.si));
  }
  m.si->setup();
  m.planner = std::make_shared<og::RRTConnect>(m.si);
  m.planner->setRange(range);
  m.simplifier = std::make_unique<og::PathSimplifier>(m.si);
}

OmplRrtConnect::~OmplRrtConnect() = default;

OmplPlan OmplRrtConnect::Plan(planning::ConstState start,
                              std::span<const std::vector<double>> goals,
                              const planning::TerminationCondition& ptc) {
  Impl& m = *impl_;
  if (goals.empty()) throw InputError("OMPL peer: no goal configuration");
  if (start.size() != m.dim)
    throw InputError(
        fmt::format("OMPL peer: start has {} joints, the space {}", start.size(), m.dim));
  for (const auto& g : goals) {
    if (g.size() != m.dim)
      throw InputError(
          fmt::format("OMPL peer: a goal has {} joints, the space {}", g.size(), m.dim));
  }
  OmplPlan out;
  const auto t0 = std::chrono::steady_clock::now();
  auto pdef = std::make_shared<ob::ProblemDefinition>(m.si);
  ob::ScopedState<ob::RealVectorStateSpace> s(m.space);
  for (std::size_t i = 0; i < m.dim; ++i)
    s[i] = start[i];
  pdef->addStartState(s);
  auto goal_states = std::make_shared<ob::GoalStates>(m.si);
  for (const auto& g : goals) {
    ob::ScopedState<ob::RealVectorStateSpace> q(m.space);
    for (std::size_t i = 0; i < m.dim; ++i)
      q[i] = g[i];
    goal_states->addState(q);
  }
  pdef->setGoal(goal_states);
  m.planner->clear();
  m.planner->setProblemDefinition(pdef);
  if (!m.planner->isSetup()) m.planner->setup();
  planning::StopReason stop = planning::StopReason::kNone;
  const ob::PlannerTerminationCondition otc([&ptc, &stop] {
    stop = ptc.Check();
    return stop != planning::StopReason::kNone;
  });
  const ob::PlannerStatus status = m.planner->solve(otc);
  out.planning_ms = MsSince(t0);
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    out.status = status == ob::PlannerStatus::INVALID_START ? planning::PlannerStatus::kInvalidStart
                 : status == ob::PlannerStatus::INVALID_GOAL ? planning::PlannerStatus::kInvalidGoal
                 : stop != planning::StopReason::kNone       ? planning::StatusOf(stop)
                                                             : planning::PlannerStatus::kTimeout;
    return out;
  }
  out.status = planning::PlannerStatus::kExactSolution;
  out.path = ToPath(*pdef->getSolutionPath()->as<og::PathGeometric>(), m.dim);
  // The reached goal: the goal state the path ends at (exactly, up to rounding).
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t g = 0; g < goals.size(); ++g) {
    double d = 0.0;
    for (std::size_t i = 0; i < m.dim; ++i)
      d += (goals[g][i] - out.path.back()[i]) * (goals[g][i] - out.path.back()[i]);
    if (d < best) {
      best = d;
      out.goal = g;
    }
  }
  return out;
}

void OmplRrtConnect::Simplify(planning::Path& path) {
  Impl& m = *impl_;
  if (path.size() < 2) return;
  og::PathGeometric p(m.si);
  ob::ScopedState<ob::RealVectorStateSpace> q(m.space);
  for (std::size_t w = 0; w < path.size(); ++w) {
    for (std::size_t i = 0; i < m.dim; ++i)
      q[i] = path[w][i];
    p.append(q.get());
  }
  m.simplifier->reduceVertices(p);
  m.simplifier->shortcutPath(p);
  path = ToPath(p, m.dim);
}

}  // namespace ambidex::bench
