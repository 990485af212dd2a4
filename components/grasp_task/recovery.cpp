#include "components/grasp_task/recovery.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace ambidex::grasp_task {

const char* ToString(StopCause cause) {
  return cause == StopCause::kStall ? "stall" : "collision_stop";
}

std::optional<StopCause> ClassifyApproachStop(bool stopped, const std::string& reason) {
  if (!stopped && reason.rfind("stalled", 0) == 0) return StopCause::kStall;
  if (stopped && reason.rfind("collision force", 0) == 0) return StopCause::kCollisionStop;
  return std::nullopt;
}

namespace {

bool Failed(const std::vector<GraspChoice>& failed, const std::string& eef,
            const std::string& grasp) {
  return std::find(failed.begin(), failed.end(), GraspChoice{eef, grasp}) != failed.end();
}

/// The smallest angle between `p` and the TCP position of a failed grasp of the same hand [rad].
double AngleToFailed(const Eigen::Vector3d& p, const EefGrasps& hand,
                     const std::vector<GraspChoice>& failed) {
  double best = std::numeric_limits<double>::infinity();
  for (const GraspInfo& g : hand.grasps) {
    if (!Failed(failed, hand.eef, g.name)) continue;
    const double norms = p.norm() * g.tcp_in_object.norm();
    const double c = norms > 0.0 ? std::clamp(p.dot(g.tcp_in_object) / norms, -1.0, 1.0) : 1.0;
    best = std::min(best, std::acos(c));
  }
  return best;
}

}  // namespace

std::vector<GraspChoice> RecoveryChoices(const std::vector<EefGrasps>& grasps,
                                         const std::vector<GraspChoice>& failed,
                                         const std::string& eef) {
  if (grasps.empty()) return {{eef, ""}};
  std::vector<GraspChoice> whole, single;
  for (const EefGrasps& hand : grasps) {
    if ((eef != "any" && hand.eef != eef) || hand.grasps.empty()) continue;
    const bool any_failed = std::any_of(failed.begin(), failed.end(),
                                        [&](const GraspChoice& f) { return f.eef == hand.eef; });
    if (!any_failed) {
      whole.push_back({hand.eef, ""});
      continue;
    }
    std::vector<std::pair<double, std::string>> left;
    for (const GraspInfo& g : hand.grasps) {
      if (!Failed(failed, hand.eef, g.name))
        left.emplace_back(AngleToFailed(g.tcp_in_object, hand, failed), g.name);
    }
    std::stable_sort(left.begin(), left.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    for (const auto& [angle, name] : left)
      single.push_back({hand.eef, name});
  }
  whole.insert(whole.end(), single.begin(), single.end());
  return whole;
}

Backoff MakeBackoff(const std::vector<double>& current, const std::vector<double>& waypoints,
                    std::size_t n, std::size_t segment) {
  Backoff out;
  const std::size_t count = waypoints.size() / n;
  if (count == 0) return out;
  segment = std::min(segment, count - 1);
  const auto row = [&](std::size_t w) {
    return std::vector<double>(waypoints.begin() + static_cast<std::ptrdiff_t>(w * n),
                               waypoints.begin() + static_cast<std::ptrdiff_t>((w + 1) * n));
  };
  const std::vector<double> passed = row(segment);
  if (current.size() == n) {
    double gap = 0.0;
    for (std::size_t j = 0; j < n; ++j)
      gap = std::max(gap, std::abs(current[j] - passed[j]));
    if (gap > 1e-9) out.retreat = current;
  }
  out.retreat.insert(out.retreat.end(), passed.begin(), passed.end());
  for (std::size_t w = segment + 1; w-- > 0;) {
    const std::vector<double> r = row(w);
    out.back.insert(out.back.end(), r.begin(), r.end());
  }
  return out;
}

std::string RecoveryStatus(const RecoveryRecord& r, int attempts) {
  return fmt::format("recovery {} of {}: {} of eef {} grasp {} at {:.0f} % ({}): {}", r.attempt,
                     attempts, ToString(r.cause), r.eef, r.grasp.empty() ? "?" : r.grasp,
                     100.0 * r.progress, r.detail, r.outcome);
}

}  // namespace ambidex::grasp_task
