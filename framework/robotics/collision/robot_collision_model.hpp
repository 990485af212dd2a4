#pragma once
/// @file
/// A robot as the collision checker sees it: numbered links, convex primitives fixed in link
/// frames, and the link pairs that may touch (adjacent links, pairs a robot description ignores).
/// Nothing robot-specific: ARMAR-III (from its URDF + eef file, see kinematic_tree_adapter.hpp)
/// and a spherized Panda both become one of these.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "framework/robotics/geometry/shape.hpp"

namespace ambidex::collision {

/// One collision primitive of a link.
struct LinkShape {
  std::size_t link = 0;         ///< link index (the index into the caller's link-pose span)
  geometry::PlacedShape shape;  ///< pose in the link frame
};

/// The robot's collision geometry and self-collision rules.
struct RobotCollisionModel {
  std::size_t num_links = 0;      ///< size of the link-pose span the checker expects
  std::vector<LinkShape> shapes;  ///< any order; links may have zero or many shapes
  std::vector<std::pair<std::size_t, std::size_t>>
      ignored_pairs;                    ///< never self-checked (unordered)
  std::vector<std::string> link_names;  ///< optional, for diagnostics (size num_links or empty)

  /// The name of link `i` for messages ("link <i>" without names).
  std::string LinkName(std::size_t i) const {
    return i < link_names.size() ? link_names[i] : "link " + std::to_string(i);
  }
};

}  // namespace ambidex::collision
