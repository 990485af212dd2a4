// Fuzz target: URDF and end-effector loading (model::KinematicTree::FromUrdfString,
// model::EndEffectorSet::Parse), behind `robot info|fk`, `plan`, `demo` and every robot of a
// scene. The first byte chooses what is fuzzed: the URDF alone, an end-effector file against
// ARMAR-III's URDF, or a URDF and an end-effector file separated by a NUL byte. Contract: a tree
// whose forward kinematics at the middle of every joint range is finite, and an end-effector set
// whose every chain ends at a link of the tree; or an InputError that names the file.
#include <cmath>
#include <string>
#include <vector>

#include "framework/robotics/model/end_effector_set.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "tests/fuzz/fuzz_contract.hpp"

namespace {

using ambidex::model::EndEffectorSet;
using ambidex::model::KinematicTree;

constexpr std::string_view kUrdf = "fuzz_input.urdf";
constexpr std::string_view kEef = "fuzz_input.eef.yaml";

const KinematicTree& Armar3() {
  static const KinematicTree tree =
      KinematicTree::FromUrdfFile(AMBIDEX_SOURCE_DIR "/robots/armar3/armar3.urdf");
  return tree;
}

/// Forward kinematics at the middle of every bounded joint range (0 for a continuous joint) must be
/// finite: a tree of finite numbers cannot put a link at NaN.
void CheckTree(const KinematicTree& tree) {
  Eigen::VectorXd q = tree.NeutralConfiguration();
  for (int d = 0; d < tree.num_dofs(); ++d)
    if (std::isfinite(tree.lower_limits()[d]) && std::isfinite(tree.upper_limits()[d]))
      q[d] = 0.5 * (tree.lower_limits()[d] + tree.upper_limits()[d]);
  std::vector<Eigen::Isometry3d> poses(tree.num_links());
  tree.ForwardKinematics(q, poses);
  for (const Eigen::Isometry3d& pose : poses)
    ambidex::fuzz::Require(pose.matrix().allFinite(), "a link pose that is not finite");
}

void NamesFile(std::string_view message, std::string_view file) {
  ambidex::fuzz::Require(message.find(file) != std::string_view::npos,
                         "an error that does not name the file", message);
}

void FuzzEndEffectors(std::string_view yaml, const KinematicTree& tree) {
  ambidex::fuzz::Expect(
      [&] {
        const EndEffectorSet set =
            EndEffectorSet::Parse(std::string(yaml), std::string(kEef), tree);
        for (const auto& eef : set.end_effectors())
          ambidex::fuzz::Require(tree.FindLink(eef.tcp_link) >= 0, "a TCP link the tree lacks",
                                 eef.name);
      },
      [](std::string_view message) { NamesFile(message, kEef); });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ambidex;
  if (size == 0) return 0;
  const int mode = data[0] % 3;
  const std::string_view rest = fuzz::AsText(data + 1, size - 1);
  if (mode == 1) {
    FuzzEndEffectors(rest, Armar3());
    return 0;
  }
  const std::size_t nul = mode == 2 ? rest.find('\0') : std::string_view::npos;
  const std::string_view urdf = rest.substr(0, nul);
  fuzz::Expect(
      [&] {
        const KinematicTree tree =
            KinematicTree::FromUrdfString(std::string(urdf), std::string(kUrdf));
        CheckTree(tree);
        if (nul != std::string_view::npos) FuzzEndEffectors(rest.substr(nul + 1), tree);
      },
      [](std::string_view message) { NamesFile(message, kUrdf); });
  return 0;
}
