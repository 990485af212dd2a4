#include "components/motion_planning/ik_rrt.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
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
  Begin(start, goals);
  Resume(ptc);
  return TakeResult();
}

void IkRrt::Begin(ConstState start, std::span<const Eigen::Isometry3d> goals) {
  space_.CheckDimension(start, "IkRrt: start");
  AMBIDEX_THROW_UNLESS(!goals.empty(), InputError, "IkRrt: no goal poses given");
  q_ = Query();
  q_.goals = goals;
  start_tree_.Clear();
  goal_forest_.Clear();
  // The only allocation, before the loop (and only if it grows).
  attempts_made_.assign(goals.size(), 0);
  if (approach_ != nullptr) solutions_.assign(goals.size() * space_.dimension(), 0.0);
  q_.max_attempts = ik_->params().max_attempts;
  // Rounds of IK: in each, every grasp not done gets attempts up to `budget`.
  q_.budget = params_.first_ik_attempts > 0 ? std::min(params_.first_ik_attempts, q_.max_attempts)
                                            : q_.max_attempts;
  q_.pending = q_.open = goals.size();
  if (!space_.SatisfiesBounds(start) || !state_checker_->IsValid(start)) {
    q_.result.status = PlannerStatus::kInvalidStart;
    q_.done = true;
    return;
  }
  start_tree_.AddRoot(start);
}

bool IkRrt::Resume(const TerminationCondition& ptc, std::uint64_t pause_at) {
  if (q_.done) return true;
  while (q_.start_node < 0) {
    if (pause_at > 0 && ptc.lane_checks() >= pause_at) return false;
    if (const StopReason reason = ptc.Check(); reason != StopReason::kNone) {
      q_.status = StatusOf(reason);
      break;
    }
    ++q_.result.iterations;
    if (q_.pending == 0 && q_.open > 0) NextIkRound();
    const bool ik_turn =
        q_.pending > 0 && (goal_forest_.size() == 0 || rng_.Bernoulli(params_.ik_probability));
    if (!(ik_turn ? IkStep(ptc) : RrtStep(ptc))) break;
  }
  Finish();
  return true;
}

void IkRrt::NextIkRound() {
  // Saturating: budget * growth may exceed int for a huge max_attempts or growth.
  const std::int64_t grown = std::int64_t{q_.budget} * params_.ik_attempts_growth;
  q_.budget = params_.ik_attempts_growth == 0
                  ? q_.max_attempts
                  : static_cast<int>(std::min<std::int64_t>(
                        q_.max_attempts, std::max<std::int64_t>(q_.budget + 1, grown)));
  q_.pending = q_.open;
}

bool IkRrt::IkStep(const TerminationCondition& ptc) {
  // Draw the k-th grasp still pending in this round.
  std::size_t k = rng_.UniformIndex(q_.pending);
  std::size_t g = 0;
  for (;; ++g) {
    if (attempts_made_[g] != kDone && attempts_made_[g] < q_.budget && k-- == 0) break;
  }
  ++q_.result.ik_calls;
  const int first = attempts_made_[g];
  const IkResult ik = ik_->SolveAttempts(q_.goals[g], start_tree_.state(0), ik_solution_, ptc,
                                         first, q_.budget - first);
  --q_.pending;
  const bool done = ik.status != PlannerStatus::kNoIkSolution || q_.budget >= q_.max_attempts;
  attempts_made_[g] = done ? kDone : q_.budget;
  q_.open -= done ? 1 : 0;
  if (ik.status == PlannerStatus::kTimeout || ik.status == PlannerStatus::kCancelled) {
    q_.status = ik.status;
    return false;
  }
  if (ik.status != PlannerStatus::kExactSolution) return true;
  // The root is the IK solution, or with an approach its pre-grasp (the approach's last line is
  // that of this solution: it was the IK's last accepted state).
  ConstState root_state = ik_solution_;
  if (approach_ != nullptr) {
    std::copy(ik_solution_.begin(), ik_solution_.end(),
              solutions_.begin() + static_cast<std::ptrdiff_t>(g * space_.dimension()));
    root_state = approach_->pre_grasp();
  }
  const std::int32_t root = goal_forest_.AddRoot(root_state);
  if (root < 0) {
    q_.status = PlannerStatus::kNodeLimit;
    return false;
  }
  goal_forest_.set_label(root, static_cast<std::int32_t>(g));  // the root's grasp
  ++q_.result.ik_solutions;
  // Try to reach the new goal from the start tree right away.
  std::int32_t reached = -1;
  const ExtendStatus c = Connect(start_tree_, root_state, ptc, &reached);
  if (c == ExtendStatus::kReached) {
    q_.start_node = reached;
    q_.goal_node = root;
    return false;
  }
  if (c == ExtendStatus::kFull) {
    q_.status = PlannerStatus::kNodeLimit;
    return false;
  }
  return true;
}

bool IkRrt::RrtStep(const TerminationCondition& ptc) {
  if (goal_forest_.size() == 0) {  // every grasp tried, none had a valid IK solution
    q_.status = PlannerStatus::kNoIkSolution;
    return false;
  }
  // An RRT-Connect step; the trees alternate roles.
  SearchTree& a = q_.start_turn ? start_tree_ : goal_forest_;
  SearchTree& b = q_.start_turn ? goal_forest_ : start_tree_;
  q_.start_turn = !q_.start_turn;
  space_.SampleUniform(rng_, sample_);
  std::int32_t added = -1;
  const ExtendStatus extend = a.Extend(sample_, params_.range, *motion_checker_, &added);
  if (extend == ExtendStatus::kFull) {
    q_.status = PlannerStatus::kNodeLimit;
    return false;
  }
  if (extend == ExtendStatus::kTrapped) return true;
  std::int32_t reached = -1;
  const ExtendStatus c = Connect(b, a.state(added), ptc, &reached);
  if (c == ExtendStatus::kReached) {
    q_.start_node = (&a == &start_tree_) ? added : reached;
    q_.goal_node = (&a == &start_tree_) ? reached : added;
    return false;
  }
  if (c == ExtendStatus::kFull) {
    q_.status = PlannerStatus::kNodeLimit;
    return false;
  }
  return true;
}

void IkRrt::Finish() {
  IkPlanResult& result = q_.result;
  result.start_tree_size = start_tree_.size();
  result.goal_tree_size = goal_forest_.size();
  q_.done = true;
  if (q_.start_node < 0) {
    result.status = q_.status;
    return;
  }
  result.grasp = goal_forest_.label(goal_forest_.RootOf(q_.goal_node));
  result.path = JoinBranches(start_tree_, q_.start_node, goal_forest_, q_.goal_node);
  result.status = PlannerStatus::kExactSolution;
  if (approach_ == nullptr) return;
  const std::size_t n = space_.dimension();
  const ConstState solution(solutions_.data() + static_cast<std::size_t>(result.grasp) * n, n);
  result.pre_grasp = static_cast<int>(result.path.size()) - 1;
  // The line is a deterministic function of the solution, accepted when the IK found it.
  AMBIDEX_THROW_UNLESS(approach_->AppendApproach(solution, result.path), std::logic_error,
                       "IkRrt: the approach line of grasp {} is no longer valid", result.grasp);
}

}  // namespace ambidex::planning
