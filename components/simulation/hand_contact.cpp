#include "components/simulation/hand_contact.hpp"

namespace ambidex::simulation {
namespace {

geometry::PlacedShape Box(const Eigen::Isometry3d& frame, const Eigen::Vector3d& centre,
                          const Eigen::Vector3d& size) {
  geometry::PlacedShape s;
  s.shape = geometry::Shape::Box(size.x(), size.y(), size.z());
  s.pose = frame * Eigen::Translation3d(centre);
  return s;
}

}  // namespace

HandContactSpec Armar3HandContact(Armar3Side side) {
  // y of the palm and finger boxes' centre: the fingers lie on y in [-0.0595, 0.0135] (left) in
  // Simox; the URDF boxes are 0.096 wide on y = -0.023 (left) / +0.023 (right).
  const double y = side == Armar3Side::kLeft ? -0.023 : 0.023;
  const Eigen::Isometry3d hand = Eigen::Isometry3d::Identity();
  constexpr double kPivotZ = 0.06525;  // Palm 2 joint: 0.036 (Palm 1) + 0.02925
  constexpr double kPivotX = -0.0087;
  constexpr double kPalm2Length = 0.0404;  // pivot to the finger bases
  constexpr double kFingerLength = 0.088;
  const geometry::PlacedShape thumb =
      Box(hand, {-0.082, 0.0, kPivotZ}, {0.104, 0.024, 0.024});  // spread along -x (q = 0)

  HandContactSpec spec;
  spec.link = side == Armar3Side::kLeft ? "hand_left" : "hand_right";
  // Closed: the URDF hand (palm 0..0.104, fingers straight 0.104..0.192, thumb).
  spec.closed = {Box(hand, {-0.009, y, 0.052}, {0.042, 0.096, 0.104}),
                 Box(hand, {-0.009, y, 0.148}, {0.026, 0.096, kFingerLength}), thumb};
  // Open: Palm 1 up to the pivot; Palm 2 + fingers turned about the hand's -y axis (Simox's axis
  // of "Hand Palm 2 L/R") by the open angle: +90 deg takes the column's z to the hand's -x.
  spec.open.push_back(Box(hand, {-0.009, y, 0.5 * kPivotZ}, {0.042, 0.096, kPivotZ}));
  const Eigen::Isometry3d pivot =
      Eigen::Translation3d(kPivotX, y, kPivotZ) *
      Eigen::AngleAxisd(kArmar3OpenPalm2Angle, -Eigen::Vector3d::UnitY());
  // The palm boxes' centre is at x = -0.009, 0.3 mm from the pivot's x.
  spec.open.push_back(Box(pivot, {-0.0003, 0.0, 0.5 * kPalm2Length}, {0.042, 0.096, kPalm2Length}));
  spec.open.push_back(Box(pivot, {-0.0003, 0.0, kPalm2Length + 0.5 * kFingerLength},
                          {0.026, 0.096, kFingerLength}));
  spec.open.push_back(thumb);
  return spec;
}

std::vector<HandContactSpec> Armar3HandContact() {
  return {Armar3HandContact(Armar3Side::kLeft), Armar3HandContact(Armar3Side::kRight)};
}

}  // namespace ambidex::simulation
