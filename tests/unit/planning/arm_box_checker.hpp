#pragma once
// A small stand-in for the collision checker in the IK-RRT and MultiEEF tests: a chain is valid
// when it is within its limits and no sample point on the segments between its joint origins lies
// inside an axis-aligned box (chain root frame) grown by `margin`. Independent of the planner.
#include <Eigen/Geometry>

#include <memory>
#include <vector>

#include "components/motion_planning/validity.hpp"
#include "framework/robotics/model/chain.hpp"

namespace ambidex::planning::testing {

/// True when every joint of `q` (chain-local) is within the chain's limits.
inline bool WithinLimits(const model::Chain& chain, ConstState q) {
  const Eigen::Map<const Eigen::VectorXd> qm(q.data(), chain.size());
  return !(qm.array() < chain.lower_limits().array()).any() &&
         !(qm.array() > chain.upper_limits().array()).any();
}

class ArmBoxChecker final : public StateChecker {
 public:
  ArmBoxChecker(const model::Chain& chain, Eigen::AlignedBox3d box, double margin)
      : chain_(chain), box_(box), grown_(box), poses_(static_cast<std::size_t>(chain.size()) + 1) {
    grown_.min().array() -= margin;
    grown_.max().array() += margin;
  }

  bool IsValid(ConstState q) override {
    ++checks_;
    if (!WithinLimits(chain_, q)) return false;
    const Eigen::Map<const Eigen::VectorXd> qm(q.data(), chain_.size());
    chain_.JointLinkPoses(qm, poses_);
    for (std::size_t i = 0; i + 1 < poses_.size(); ++i) {
      for (int k = 0; k <= 4; ++k) {
        const Eigen::Vector3d p =
            poses_[i].translation() +
            (poses_[i + 1].translation() - poses_[i].translation()) * (k / 4.0);
        if (grown_.contains(p)) return false;
      }
    }
    return true;
  }
  std::size_t dof() const override { return static_cast<std::size_t>(chain_.size()); }
  std::uint64_t state_checks() const override { return checks_; }
  void ResetCounters() override { checks_ = 0; }
  std::unique_ptr<StateChecker> Clone() const override {
    return std::make_unique<ArmBoxChecker>(chain_, box_, (grown_.max() - box_.max()).x());
  }

  const Eigen::AlignedBox3d& box() const { return box_; }

 private:
  const model::Chain& chain_;
  Eigen::AlignedBox3d box_;
  Eigen::AlignedBox3d grown_;
  std::vector<Eigen::Isometry3d> poses_;
  std::uint64_t checks_ = 0;
};

/// Re-checks every segment of `path` at `resolution` (max joint step) with `checker`.
inline bool PathValidAt(const Path& path, StateChecker& checker, double resolution) {
  std::vector<double> q(path.dimension());
  for (std::size_t s = 0; s + 1 < path.size(); ++s) {
    const int n =
        std::max(1, static_cast<int>(std::ceil(StateSpace::MaxJointDistance(path[s], path[s + 1]) /
                                               resolution)));
    for (int k = 0; k <= n; ++k) {
      for (std::size_t i = 0; i < q.size(); ++i) {
        q[i] = path[s][i] + (path[s + 1][i] - path[s][i]) * k / n;
      }
      if (!checker.IsValid(q)) return false;
    }
  }
  return true;
}

}  // namespace ambidex::planning::testing
