#include "components/perception/hand_marker_tracker.hpp"

namespace ambidex::perception {

HandMarkerTracker::HandMarkerTracker(const model::KinematicTree& tree,
                                     const HandMarkerTrackerParams& params)
    : params_(params) {
  for (const MarkerMount& m : params_.markers)
    links_.push_back(tree.LinkIndex(m.link));
}

Eigen::Vector3d HandMarkerTracker::TruePosition(const StereoHead& head, std::size_t marker) const {
  return head.true_poses()[links_[marker]] * params_.markers[marker].offset;
}

void HandMarkerTracker::Track(StereoHead& head, std::vector<MarkerObservation>& out) const {
  out.resize(params_.markers.size());
  for (std::size_t i = 0; i < params_.markers.size(); ++i) {
    out[i].link = params_.markers[i].link;
    const auto seen = head.ObservePoint(TruePosition(head, i), links_[i]);
    out[i].visible = seen.has_value();
    out[i].position_in_base = seen ? *seen : Eigen::Vector3d::Zero();
  }
}

}  // namespace ambidex::perception
