#include "components/grasp_task/lift_planner.hpp"

#include <cmath>
#include <exception>
#include <optional>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/model/chain.hpp"

namespace ambidex::grasp_task {

void LiftParams::Validate() const {
  if (!std::isfinite(height) || height <= 0.0 || height > 0.5)
    throw InputError(fmt::format("lift: height must be in (0, 0.5] m (got {})", height));
  if (steps < 1 || steps > 100)
    throw InputError(fmt::format("lift: steps must be in [1, 100] (got {})", steps));
  if (!std::isfinite(max_joint_step) || max_joint_step <= 0.0)
    throw InputError(fmt::format("lift: max_joint_step must be > 0 (got {})", max_joint_step));
  if (!up.allFinite() || up.norm() < 1e-9) throw InputError("lift: up must be a non-zero vector");
  ik.Validate();
}

LiftPlanner::LiftPlanner(const std::string& urdf, const std::string& end_effectors,
                         LiftParams params)
    : params_(std::move(params)) {
  params_.Validate();
  params_.up.normalize();
  tree_ = std::make_unique<const model::KinematicTree>(model::KinematicTree::FromUrdfFile(urdf));
  eefs_ = std::make_unique<const model::EndEffectorSet>(
      model::EndEffectorSet::Load(end_effectors, *tree_));
}

LiftPlanner::~LiftPlanner() = default;

bool LiftPlanner::Plan(const std::string& eef, std::span<const std::string> joints,
                       std::span<const std::string> state_names,
                       std::span<const double> state_positions, std::vector<double>& waypoints,
                       std::string& reason) const {
  waypoints.clear();
  const model::EndEffector* e = eefs_->Find(eef);
  if (e == nullptr) {
    reason = fmt::format("unknown end effector '{}'", eef);
    return false;
  }
  if (state_names.size() != state_positions.size()) {
    reason = fmt::format("joint state has {} names but {} positions", state_names.size(),
                         state_positions.size());
    return false;
  }
  std::optional<model::Chain> chain;
  try {
    chain = joints.empty() ? eefs_->MakeChain(*tree_, eef, false)
                           : model::Chain::FromJoints(*tree_, joints, e->tcp_link);
  } catch (const std::exception& ex) {
    reason = ex.what();
    return false;
  }
  // The believed full configuration; chain joints must be measured.
  Eigen::VectorXd q = tree_->NeutralConfiguration();
  std::vector<bool> seen(static_cast<std::size_t>(tree_->num_dofs()), false);
  for (std::size_t i = 0; i < state_names.size(); ++i) {
    const int joint = tree_->FindJoint(state_names[i]);
    if (joint < 0 || !tree_->joint(joint).movable()) continue;
    const int dof = tree_->DofIndex(state_names[i]);
    if (!std::isfinite(state_positions[i])) {
      reason = fmt::format("joint state of '{}' is not finite", state_names[i]);
      return false;
    }
    q[dof] = state_positions[i];
    seen[static_cast<std::size_t>(dof)] = true;
  }
  for (int dof : chain->dofs()) {
    if (!seen[static_cast<std::size_t>(dof)]) {
      reason = fmt::format("joint state has no '{}'", tree_->dof_joint(dof).name);
      return false;
    }
  }
  std::vector<Eigen::Isometry3d> poses(static_cast<std::size_t>(tree_->num_links()));
  tree_->ForwardKinematics(q, poses);
  const Eigen::Isometry3d root = poses[static_cast<std::size_t>(chain->root_link())];
  Eigen::VectorXd current(chain->size());
  chain->Gather(q, current);
  // Start inside the limits (an encoder reading may sit a hair outside).
  current = current.cwiseMax(chain->lower_limits()).cwiseMin(chain->upper_limits());
  const Eigen::Isometry3d tcp0 = root * chain->TipPose(current);

  planning::IkParams ik = params_.ik;
  ik.max_attempts = 1;  // from the previous solution only: no jump to another IK branch
  planning::IkSolver solver(*chain, ik);
  const auto n = static_cast<std::size_t>(chain->size());
  waypoints.reserve(n * static_cast<std::size_t>(params_.steps + 1));
  waypoints.insert(waypoints.end(), current.data(), current.data() + n);
  for (int k = 1; k <= params_.steps; ++k) {
    Eigen::Isometry3d target = tcp0;
    target.translation() += params_.up * (params_.height * k / params_.steps);
    const planning::IkResult r =
        solver.Solve(root.inverse() * target, std::span<const double>(current.data(), n));
    if (r.status != planning::PlannerStatus::kExactSolution) {
      reason = fmt::format("no IK solution {:.1f} cm above the grasp",
                           100.0 * params_.height * k / params_.steps);
      waypoints.clear();
      return false;
    }
    const Eigen::Map<const Eigen::VectorXd> next(r.q.data(), static_cast<Eigen::Index>(n));
    const double step = (next - current).cwiseAbs().maxCoeff();
    if (step > params_.max_joint_step) {
      reason = fmt::format("IK jumped {:.2f} rad between lift waypoints {} and {}", step, k - 1, k);
      waypoints.clear();
      return false;
    }
    current = next;
    waypoints.insert(waypoints.end(), r.q.begin(), r.q.end());
  }
  return true;
}

}  // namespace ambidex::grasp_task
