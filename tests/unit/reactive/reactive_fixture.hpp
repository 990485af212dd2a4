#pragma once
// ARMAR-III with a simulator for the reactive tests: the tree, the end effectors, one arm chain
// per hand, and the believed joint state of the simulator in the tree's dof order.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "components/simulation/simulator.hpp"
#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"

namespace ambidex::reactive::testing {

inline const std::string kArmar3Dir = AMBIDEX_SOURCE_DIR "/robots/armar3";

struct Armar3 {
  model::KinematicTree tree = model::KinematicTree::FromUrdfFile(kArmar3Dir + "/armar3.urdf");
  model::EndEffectorSet eefs = model::EndEffectorSet::Load(kArmar3Dir + "/armar3.eef.yaml", tree);
  model::Chain left = eefs.MakeChain(tree, "left", false);
  model::Chain right = eefs.MakeChain(tree, "right", false);

  /// A bent, well-conditioned left arm pose inside the limits (chain order); its negation is one
  /// of the right arm.
  static Eigen::VectorXd Bent() {
    Eigen::VectorXd q(7);
    q << 0.2, -0.4, 0.2, -0.8, -0.3, 0.1, 0.1;
    return q;
  }
};

/// Simulator joints <-> tree dofs.
struct JointMap {
  std::vector<int> dof_of_sim;  ///< tree dof of each simulator joint
  std::vector<int> sim_of_dof;  ///< simulator joint of each tree dof (-1: none)

  JointMap(const model::KinematicTree& tree, const simulation::Simulator& sim)
      : sim_of_dof(static_cast<std::size_t>(tree.num_dofs()), -1) {
    for (const std::string& name : sim.joint_names()) {
      dof_of_sim.push_back(tree.DofIndex(name));
      sim_of_dof[static_cast<std::size_t>(dof_of_sim.back())] =
          static_cast<int>(dof_of_sim.size()) - 1;
    }
  }
  Eigen::Index SimIndexOfDof(int dof) const {
    return static_cast<Eigen::Index>(sim_of_dof[static_cast<std::size_t>(dof)]);
  }
  /// Simulator vector -> tree vector (size num_dofs). Real-time safe when `out` has that size.
  void ToTree(const Eigen::VectorXd& sim_values, Eigen::VectorXd& out) const {
    for (std::size_t j = 0; j < dof_of_sim.size(); ++j)
      out[dof_of_sim[j]] = sim_values[static_cast<Eigen::Index>(j)];
  }
  /// Tree vector -> simulator vector.
  void ToSim(const Eigen::VectorXd& tree_values, Eigen::VectorXd& out) const {
    for (std::size_t j = 0; j < dof_of_sim.size(); ++j)
      out[static_cast<Eigen::Index>(j)] = tree_values[dof_of_sim[j]];
  }
};

/// Simulator params with exact encoders (no offset, noise or quantisation) when `exact`.
inline simulation::SimulatorParams SimParams(bool exact, std::uint64_t seed = 3) {
  simulation::SimulatorParams p;
  p.seed = seed;
  if (exact) {
    p.encoder_offset_std = 0.0;
    p.encoder_noise_std = 0.0;
    p.encoder_quantum = 0.0;
  }
  return p;
}

}  // namespace ambidex::reactive::testing
