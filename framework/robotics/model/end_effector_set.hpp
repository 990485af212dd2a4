#pragma once
/// @file
/// The end effectors of a robot and the link pairs whose collisions are ignored, read from an
/// `*.eef.yaml` file (format documented at the top of robots/armar3/armar3.eef.yaml; an SRDF's
/// groups, end effectors and disabled collisions in YAML). Robot-agnostic: ARMAR-III's two arms
/// and the Panda's single arm use the same file format and the same code.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "framework/common/check.hpp"
#include "framework/robotics/model/chain.hpp"
#include "framework/robotics/model/kinematic_tree.hpp"
#include "framework/robotics/model/planar_base.hpp"

namespace ambidex::model {

/// A visual marker on a hand (paper V-E: the red ball the head's cameras track): a point fixed in
/// one of the hand links. Perception triangulates it; execution combines it with the kinematic
/// hand orientation (the hybrid hand pose), so both must agree on where it is.
struct HandMarker {
  std::string link;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< [m] in the link's frame
};

/// One collision shape of a link, named by its URDF `<collision name>`.
struct ShapeRef {
  std::string link;
  std::string name;
  int index = -1;  ///< index into the link's `collision` list (KinematicTree)
};

/// One end effector: the arm chain that moves it, its TCP and its hand links.
struct EndEffector {
  std::string name;
  /// Movable joints from the chain root to the hand, in order.
  std::vector<std::string> chain;
  /// Joints that may be put in front of `chain` (ARMAR-III's hip); may be empty.
  std::vector<std::string> prefix_joints;
  std::string tcp_link;
  /// Links of the hand (may touch the grasped object), the TCP among them or not.
  std::vector<std::string> hand_links;
  /// The hand's contact geometry (`contact_shapes: {LINK: [NAME, ...]}`): shapes of hand links
  /// that may touch the grasped object (fingers, thumb). When empty every shape of the hand links
  /// may; otherwise only these, and the rest of the hand (the palm) must keep clear of it.
  std::vector<ShapeRef> contact_shapes;
  /// The hand's visual marker, when the file gives one (`marker: {link, offset}`).
  std::optional<HandMarker> marker;
};

/// A link pair never checked for collision, with the reason of the file.
struct DisabledPair {
  std::string link1;
  std::string link2;
  std::string reason;
};

/// The end effectors of one robot, validated against its kinematic tree.
class EndEffectorSet final {
 public:
  /// Reads and validates an end-effector file.
  /// @throws InputError "file:line:col: message" on a YAML syntax error, a missing or unknown
  ///   key, a wrong type, or a joint or link that the tree does not have, or a chain that is
  ///   not a path of the tree, or a contact shape that is not a named shape of a hand link.
  static EndEffectorSet Load(const std::string& path, const KinematicTree& tree);
  /// As Load(), from a YAML document in memory; `source` names it in messages.
  static EndEffectorSet Parse(const std::string& yaml, const std::string& source,
                              const KinematicTree& tree);

  const std::vector<EndEffector>& end_effectors() const { return end_effectors_; }
  const std::vector<DisabledPair>& disabled_pairs() const { return disabled_; }
  /// The robot's holonomic base (`platform:`), when the file declares one (planar_base.hpp).
  const std::optional<PlanarBase>& platform() const { return platform_; }
  /// The end effector called `name`, or nullptr.
  const EndEffector* Find(std::string_view name) const;
  /// The end effector called `name`. @throws InputError naming the known ones when absent.
  const EndEffector& Get(std::string_view name) const;

  /// The chain of an end effector (with the prefix joints in front when `with_prefix`, and the
  /// platform's joints in front of those when `with_platform`), ending at its TCP.
  /// @throws InputError when `name` is unknown, or `with_platform` and the file declares no
  ///   platform or `tree` lacks its joints (a tree without LoadWithPlanarBase).
  Chain MakeChain(const KinematicTree& tree, std::string_view name, bool with_prefix,
                  bool with_platform = false) const;

  /// True when the pair (a, b) (link indices of the tree it was loaded for, either order) is
  /// disabled. Constant time.
  bool IsDisabled(int link_a, int link_b) const {
    AMBIDEX_ASSERT(static_cast<size_t>(link_a) < num_links_ &&
                   static_cast<size_t>(link_b) < num_links_);
    return disabled_matrix_[static_cast<size_t>(link_a) * num_links_ + link_b];
  }

 private:
  std::vector<EndEffector> end_effectors_;
  std::vector<DisabledPair> disabled_;
  std::optional<PlanarBase> platform_;
  std::vector<bool> disabled_matrix_;
  size_t num_links_ = 0;
};

}  // namespace ambidex::model
