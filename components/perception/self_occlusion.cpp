#include "components/perception/self_occlusion.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/robotics/collision/sphere_cover.hpp"

namespace ambidex::perception {

SelfOcclusion::SelfOcclusion(const model::KinematicTree& tree, double padding) {
  if (!std::isfinite(padding) || padding < 0.0) {
    throw InputError(fmt::format("self occlusion: padding must be >= 0 (got {})", padding));
  }
  for (int l = 0; l < tree.num_links(); ++l) {
    for (const geometry::PlacedShape& s : tree.link(l).collision) {
      for (const collision::CoverSphere& c : collision::CoverWithSpheres(s.shape, 0.15, 27))
        spheres_.push_back({l, s.pose * c.centre, c.radius + padding});
    }
  }
}

int SelfOcclusion::BlockingLink(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                std::span<const Eigen::Isometry3d> link_poses,
                                int ignore_link) const {
  const Eigen::Vector3d d = to - from;
  const double length2 = d.squaredNorm();
  double best = std::numeric_limits<double>::infinity();
  int link = -1;
  for (const Sphere& s : spheres_) {
    if (s.link == ignore_link) continue;
    const Eigen::Vector3d c = link_poses[static_cast<std::size_t>(s.link)] * s.center;
    const double r2 = s.radius * s.radius;
    if ((c - from).squaredNorm() <= r2 || (c - to).squaredNorm() <= r2) continue;  // exempt
    // Closest point of the segment to the centre.
    const double t = length2 > 0.0 ? std::clamp((c - from).dot(d) / length2, 0.0, 1.0) : 0.0;
    if ((from + t * d - c).squaredNorm() < r2 && t < best) {
      best = t;
      link = s.link;
    }
  }
  return link;
}

bool SelfOcclusion::Blocked(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                            std::span<const Eigen::Isometry3d> link_poses, int ignore_link) const {
  return BlockingLink(from, to, link_poses, ignore_link) >= 0;
}

}  // namespace ambidex::perception
