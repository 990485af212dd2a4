#pragma once
/// @file
/// Joint states arrive as (name, position) lists in the sender's joint order (the simulator's
/// depth-first order), the kinematics wants one vector in the tree's configuration order. A
/// JointMap matches the names once and reuses the match while the sender's name list stays the
/// same, so the per-message work is a name comparison and a gather, without allocation.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::model {

/// What JointMap::Fill found.
enum class JointFillStatus {
  kOk,
  kSizeMismatch,  ///< names and positions differ in length (nothing written)
  kNotFinite,     ///< a position of a joint of the tree is NaN or infinite (nothing written)
};

/// Name-matched copy of joint states into a tree's configuration vector.
class JointMap final {
 public:
  /// @pre `tree` outlives this object.
  explicit JointMap(const KinematicTree& tree);

  /// Writes the positions of the joints the tree knows into `q` (size tree.num_dofs()); names
  /// the tree does not have are ignored, dofs the message does not name keep their value in q.
  /// @param bad_index set to the offending message index for kNotFinite (may be null).
  /// Allocates only when the name list differs from the previous call's.
  /// @pre q.size() == tree.num_dofs().
  JointFillStatus Fill(std::span<const char* const> names, std::span<const double> positions,
                       Eigen::Ref<Eigen::VectorXd> q, std::size_t* bad_index = nullptr);

  /// Dofs of the tree that the last name list did not name (0 when every dof is covered).
  int missing() const { return missing_; }
  /// Names of the last list that the tree does not know.
  int unknown() const { return unknown_; }

 private:
  void Match(std::span<const char* const> names);

  const KinematicTree* tree_;
  std::vector<std::string> names_;  ///< the name list the match is for
  std::vector<int> dof_of_;         ///< per message index: tree dof, or -1
  int missing_ = 0;
  int unknown_ = 0;
};

}  // namespace ambidex::model
