#pragma once
/// @file
/// Stereo tracking of the red marker mounted on each hand (paper V-E, [21]): the marker's TRUE
/// position (a fixed point on a hand link, moved by the true joints) is triangulated through the
/// head's cameras like every other point (StereoHead), so it carries the same head error as the
/// perceived objects. Only the position is tracked; the execution combines it with the
/// kinematic hand orientation (the hybrid hand pose of equation 3).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "components/perception/stereo_head.hpp"

namespace ambidex::perception {

/// One marker: the link it is mounted on and its position in that link's frame.
struct MarkerMount {
  std::string link;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< [m] in the link frame
};

/// Parameters of HandMarkerTracker. The defaults put one marker at the origin of each hand link
/// of ARMAR-III (the real marker's offset is not in the Simox data; set it per robot).
struct HandMarkerTrackerParams {
  std::vector<MarkerMount> markers = {{"hand_left", Eigen::Vector3d::Zero()},
                                      {"hand_right", Eigen::Vector3d::Zero()}};
};

/// One marker observation.
struct MarkerObservation {
  std::string link;  ///< the hand link the marker is on
  bool visible = false;
  /// Triangulated position in the believed base_link frame; meaningful only when visible.
  Eigen::Vector3d position_in_base = Eigen::Vector3d::Zero();
};

/// Tracks the hand markers of one robot.
class HandMarkerTracker final {
 public:
  /// @throws InputError naming the link when a marker's link is not in `tree`.
  HandMarkerTracker(const model::KinematicTree& tree, const HandMarkerTrackerParams& params = {});

  /// Observes every marker once through `head` (Update()d with the current joints); `out` is
  /// resized to one entry per marker, in parameter order. Draws noise from head.rng().
  void Track(StereoHead& head, std::vector<MarkerObservation>& out) const;

  /// The true marker position in the true base_link frame for head's last Update().
  Eigen::Vector3d TruePosition(const StereoHead& head, std::size_t marker) const;

 private:
  HandMarkerTrackerParams params_;
  std::vector<int> links_;
};

}  // namespace ambidex::perception
