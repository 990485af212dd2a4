#include "components/motion_planning/ik_rrt.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "components/motion_planning/rrt_connect.hpp"
#include "framework/common/check.hpp"

namespace ambidex::planning {

namespace {
constexpr int kDone = -1;
}  // namespace

void IkRrtParams::Validate() const {
  AMBIDEX_THROW_UNLESS(std::isfinite(range) && range > 0.0, InputError,
                       "IkRrt: range must be > 0, got {}", range);
  AMBIDEX_THROW_UNLESS(max_nodes >= 2 && max_nodes <= (std::size_t{1} << 30), InputError,
                       "IkRrt: max_nodes must be in [2, 2^30], got {}", max_nodes);
  AMBIDEX_THROW_UNLESS(ik_probability >= 0.0 && ik_probability <= 1.0, InputError,
                       "IkRrt: ik_probability must be in [0, 1], got {}", ik_probability);
  AMBIDEX_THROW_UNLESS(first_ik_attempts >= 0, InputError,
                       "IkRrt: first_ik_attempts must be >= 0, got {}", first_ik_attempts);
  AMBIDEX_THROW_UNLESS(ik_attempts_growth >= 0, InputError,
                       "IkRrt: ik_attempts_growth must be >= 0, got {}", ik_attempts_growth);
}

IkRrt::IkRrt(const StateSpace& space, StateChecker& state_checker, MotionChecker& motion_checker,
             IkSolver& ik, IkRrtParams params)
    : space_(space),
      state_checker_(&state_checker),
      motion_checker_(&motion_checker),
      ik_(&ik),
      params_((params.Validate(), params)),
      rng_(params.seed),
      start_tree_(space_, params.max_nodes),
      goal_forest_(space_, params.max_nodes),
      sample_(space.dimension()),
      target_(space.dimension()),
      ik_solution_(space.dimension()) {
  AMBIDEX_THROW_UNLESS(static_cast<std::size_t>(ik.chain().size()) == space.dimension(), InputError,
                       "IkRrt: the IK chain has {} joints but the space has {}", ik.chain().size(),
                       space.dimension());
}

bool IkRrt::CanRebind(const StateSpace& space, const IkRrtParams& params) const {
  const auto w = space.weights();
  const auto v = space_.weights();
  return space.dimension() == space_.dimension() && params.max_nodes == params_.max_nodes &&
         std::equal(w.begin(), w.end(), v.begin(), v.end());
}

void IkRrt::Rebind(const StateSpace& space, StateChecker& state_checker,
                   MotionChecker& motion_checker, IkSolver& ik, const IkRrtParams& params) {
  params.Validate();
  AMBIDEX_THROW_UNLESS(CanRebind(space, params), InputError,
                       "IkRrt: cannot rebind to a space of dimension {} / {} nodes (have {} / {})",
                       space.dimension(), params.max_nodes, space_.dimension(), params_.max_nodes);
  AMBIDEX_THROW_UNLESS(static_cast<std::size_t>(ik.chain().size()) == space.dimension(), InputError,
                       "IkRrt: the IK chain has {} joints but the space has {}", ik.chain().size(),
                       space.dimension());
  space_ = space;
  state_checker_ = &state_checker;
  motion_checker_ = &motion_checker;
  ik_ = &ik;
  params_ = params;
  rng_.Seed(params.seed);
}

ExtendStatus IkRrt::Connect(SearchTree& tree, ConstState target, const TerminationCondition& ptc,
                            std::int32_t* reached) {
  std::copy(target.begin(), target.end(), target_.begin());
  return tree.Connect(target_, params_.range, *motion_checker_, params_.connect, ptc, reached);
}

IkPlanResult IkRrt::Solve(ConstState start, std::span<const Eigen::Isometry3d> goals,
                          const TerminationCondition& ptc) {
  space_.CheckDimension(start, "IkRrt: start");
  AMBIDEX_THROW_UNLESS(!goals.empty(), InputError, "IkRrt: no goal poses given");
  IkPlanResult result;
  start_tree_.Clear();
  goal_forest_.Clear();
  // The only allocation, before the loop (and only if it grows).
  attempts_made_.assign(goals.size(), 0);
  if (!space_.SatisfiesBounds(start) || !state_checker_->IsValid(start)) {
    result.status = PlannerStatus::kInvalidStart;
    return result;
  }
  start_tree_.AddRoot(start);
  const int max_attempts = ik_->params().max_attempts;
  // Rounds of IK: in each, every grasp not done gets attempts up to `budget`.
  int budget = params_.first_ik_attempts > 0 ? std::min(params_.first_ik_attempts, max_attempts)
                                             : max_attempts;
  std::size_t pending = goals.size();  // grasps with fewer than `budget` attempts, not done
  std::size_t open = goals.size();     // grasps not done

  // The two nodes joined by a solution: one in the start tree, one in the goal forest.
  std::int32_t start_node = -1;
  std::int32_t goal_node = -1;
  PlannerStatus status = PlannerStatus::kExactSolution;
  bool start_turn = true;
  while (start_node < 0) {
    if (const StopReason reason = ptc.Check(); reason != StopReason::kNone) {
      status = StatusOf(reason);
      break;
    }
    ++result.iterations;
    if (pending == 0 && open > 0) {  // the next round
      budget =
          params_.ik_attempts_growth == 0
              ? max_attempts
              : std::min(max_attempts, std::max(budget + 1, budget * params_.ik_attempts_growth));
      pending = open;
    }
    if (pending > 0 && (goal_forest_.size() == 0 || rng_.Bernoulli(params_.ik_probability))) {
      // Draw the k-th grasp still pending in this round.
      std::size_t k = rng_.UniformIndex(pending);
      std::size_t g = 0;
      for (;; ++g) {
        if (attempts_made_[g] != kDone && attempts_made_[g] < budget && k-- == 0) break;
      }
      ++result.ik_calls;
      const int first = attempts_made_[g];
      const IkResult ik =
          ik_->SolveAttempts(goals[g], start, ik_solution_, ptc, first, budget - first);
      --pending;
      const bool done = ik.status != PlannerStatus::kNoIkSolution || budget >= max_attempts;
      attempts_made_[g] = done ? kDone : budget;
      open -= done ? 1 : 0;
      if (ik.status == PlannerStatus::kExactSolution) {
        const std::int32_t root = goal_forest_.AddRoot(ik_solution_);
        if (root < 0) {
          status = PlannerStatus::kNodeLimit;
          break;
        }
        goal_forest_.set_label(root, static_cast<std::int32_t>(g));  // the root's grasp
        ++result.ik_solutions;
        // Try to reach the new goal from the start tree right away.
        std::int32_t reached = -1;
        const ExtendStatus c = Connect(start_tree_, ik_solution_, ptc, &reached);
        if (c == ExtendStatus::kReached) {
          start_node = reached;
          goal_node = root;
          break;
        }
        if (c == ExtendStatus::kFull) {
          status = PlannerStatus::kNodeLimit;
          break;
        }
      } else if (ik.status == PlannerStatus::kTimeout || ik.status == PlannerStatus::kCancelled) {
        status = ik.status;
        break;
      }
      continue;
    }
    if (goal_forest_.size() == 0) {  // every grasp tried, none had a valid IK solution
      status = PlannerStatus::kNoIkSolution;
      break;
    }
    // An RRT-Connect step; the trees alternate roles.
    SearchTree& a = start_turn ? start_tree_ : goal_forest_;
    SearchTree& b = start_turn ? goal_forest_ : start_tree_;
    start_turn = !start_turn;
    space_.SampleUniform(rng_, sample_);
    std::int32_t added = -1;
    const ExtendStatus extend = a.Extend(sample_, params_.range, *motion_checker_, &added);
    if (extend == ExtendStatus::kFull) {
      status = PlannerStatus::kNodeLimit;
      break;
    }
    if (extend == ExtendStatus::kTrapped) continue;
    std::int32_t reached = -1;
    const ExtendStatus c = Connect(b, a.state(added), ptc, &reached);
    if (c == ExtendStatus::kReached) {
      start_node = (&a == &start_tree_) ? added : reached;
      goal_node = (&a == &start_tree_) ? reached : added;
      break;
    }
    if (c == ExtendStatus::kFull) {
      status = PlannerStatus::kNodeLimit;
      break;
    }
  }
  result.start_tree_size = start_tree_.size();
  result.goal_tree_size = goal_forest_.size();
  if (start_node < 0) {
    result.status = status;
    return result;
  }
  result.grasp = goal_forest_.label(goal_forest_.RootOf(goal_node));
  result.path = JoinBranches(start_tree_, start_node, goal_forest_, goal_node);
  result.status = PlannerStatus::kExactSolution;
  return result;
}

}  // namespace ambidex::planning
