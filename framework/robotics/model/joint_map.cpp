#include "framework/robotics/model/joint_map.hpp"

#include <cmath>
#include <cstring>

#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::model {

JointMap::JointMap(const KinematicTree& tree) : tree_(&tree), missing_(tree.num_dofs()) {}

void JointMap::Match(std::span<const char* const> names) {
  names_.assign(names.size(), std::string());
  dof_of_.assign(names.size(), -1);
  std::vector<bool> covered(static_cast<std::size_t>(tree_->num_dofs()), false);
  unknown_ = 0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    names_[i] = names[i] ? names[i] : "";
    const int joint = tree_->FindJoint(names_[i]);
    if (joint >= 0 && tree_->joint(joint).movable()) {
      dof_of_[i] = tree_->DofIndex(names_[i]);
      covered[static_cast<std::size_t>(dof_of_[i])] = true;
    } else {
      ++unknown_;
    }
  }
  missing_ = 0;
  for (bool c : covered)
    missing_ += c ? 0 : 1;
}

JointFillStatus JointMap::Fill(std::span<const char* const> names,
                               std::span<const double> positions, Eigen::Ref<Eigen::VectorXd> q,
                               std::size_t* bad_index) {
  if (names.size() != positions.size()) return JointFillStatus::kSizeMismatch;
  bool same = names.size() == names_.size();
  for (std::size_t i = 0; same && i < names.size(); ++i)
    same = std::strcmp(names[i] ? names[i] : "", names_[i].c_str()) == 0;
  if (!same) Match(names);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (dof_of_[i] >= 0 && !std::isfinite(positions[i])) {
      if (bad_index != nullptr) *bad_index = i;
      return JointFillStatus::kNotFinite;
    }
  }
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (dof_of_[i] >= 0) q[dof_of_[i]] = positions[i];
  }
  return JointFillStatus::kOk;
}

}  // namespace ambidex::model
