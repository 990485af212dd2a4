#include "components/motion_planning/shortcut_smoother.hpp"

#include <algorithm>
#include <utility>

#include "framework/common/check.hpp"

namespace ambidex::planning {

namespace {
// Shortcuts that save less than this (relative to the path length) count as no improvement,
// so rounding noise cannot keep the smoother busy.
constexpr double kRelativeImprovement = 1e-9;
}  // namespace

void ShortcutParams::Validate() const {
  AMBIDEX_THROW_UNLESS(cycles >= 0, InputError, "ShortcutSmoother: cycles must be >= 0, got {}",
                       cycles);
  AMBIDEX_THROW_UNLESS(max_idle_cycles >= 0, InputError,
                       "ShortcutSmoother: max_idle_cycles must be >= 0, got {}", max_idle_cycles);
  AMBIDEX_THROW_UNLESS(min_relative_gain >= 0.0 && min_relative_gain < 1.0, InputError,
                       "ShortcutSmoother: min_relative_gain must be in [0, 1), got {}",
                       min_relative_gain);
  AMBIDEX_THROW_UNLESS(partial_probability >= 0.0 && partial_probability <= 1.0, InputError,
                       "ShortcutSmoother: partial_probability must be in [0, 1], got {}",
                       partial_probability);
}

ShortcutSmoother::ShortcutSmoother(const StateSpace& space, MotionChecker& motion_checker,
                                   ShortcutParams params)
    : space_(space),
      motion_checker_(motion_checker),
      params_((params.Validate(), params)),
      rng_(params.seed),
      qa_(space.dimension()),
      qb_(space.dimension()),
      qc_(space.dimension()),
      mask_(space.dimension(), 0),
      scratch_(space.dimension()) {}

void ShortcutSmoother::UpdateCumulativeLengths(const Path& path) {
  cumulative_.resize(path.size());
  cumulative_[0] = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    cumulative_[i] = cumulative_[i - 1] + space_.Distance(path[i - 1], path[i]);
  }
}

std::size_t ShortcutSmoother::SegmentAt(double s) const {
  // The last i with cumulative_[i] <= s, as a segment index in [0, size - 2].
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  const std::size_t i =
      it == cumulative_.begin() ? 0 : static_cast<std::size_t>(it - cumulative_.begin()) - 1;
  return std::min(i, cumulative_.size() - 2);
}

SmoothResult ShortcutSmoother::Smooth(Path& path, const TerminationCondition& ptc) {
  AMBIDEX_THROW_UNLESS(path.dimension() == space_.dimension(), InputError,
                       "ShortcutSmoother: path dimension {} differs from space dimension {}",
                       path.dimension(), space_.dimension());
  SmoothResult result;
  result.raw_length = PathLength(space_, path);
  edge_checks_ = 0;
  known_end_checks_ = 0;
  // A shortcut adds at most two waypoints: reserve for every cycle up front, in every buffer
  // (path and scratch_, known_ and known_scratch_ swap), so the cycles never allocate.
  const std::size_t most = path.size() + 2 * static_cast<std::size_t>(params_.cycles) + 2;
  path.Reserve(most);
  scratch_.Reserve(most);
  cumulative_.reserve(most);
  known_.reserve(most);
  known_scratch_.reserve(most);
  // True while the path is exactly what a complete vertex pass left: then every pair of
  // waypoints two or more apart is known to be blocked.
  bool vertex_pass_current = false;
  if (params_.greedy_vertices && path.size() >= 3) {
    bool complete = false;
    result.greedy_removed = VertexPass(path, ptc, false, complete);
    vertex_pass_current = complete;
    // Every survivor of a complete pass was an anchor that saw no survivor beyond its successor.
    known_.assign(path.size(), complete ? 1 : 0);
  } else {
    known_.assign(path.size(), 0);
  }
  if (path.size() >= 3) {
    UpdateCumulativeLengths(path);
    int idle = 0;
    for (int cycle = 0; cycle < params_.cycles; ++cycle) {
      if (const StopReason reason = ptc.Check(); reason != StopReason::kNone) {
        result.status =
            reason == StopReason::kCancelled ? PlannerStatus::kCancelled : PlannerStatus::kTimeout;
        break;
      }
      if (params_.max_idle_cycles > 0 && idle >= params_.max_idle_cycles) break;
      if (path.size() < 3) break;
      ++result.cycles;
      ++idle;
      const double total = cumulative_.back();
      double s1 = rng_.Uniform(0.0, total);
      double s2 = rng_.Uniform(0.0, total);
      if (s1 > s2) std::swap(s1, s2);
      const std::size_t i1 = SegmentAt(s1);
      const std::size_t i2 = SegmentAt(s2);
      if (i1 == i2) continue;  // both on one straight segment: nothing to gain
      auto point_on = [&](std::size_t seg, double s, std::vector<double>& out) {
        const double len = cumulative_[seg + 1] - cumulative_[seg];
        const double t = len > 0.0 ? std::clamp((s - cumulative_[seg]) / len, 0.0, 1.0) : 0.0;
        space_.Interpolate(path[seg], path[seg + 1], t, out);
      };
      point_on(i1, s1, qa_);
      point_on(i2, s2, qb_);
      const double min_gain = std::max(kRelativeImprovement, params_.min_relative_gain) * total;
      if (params_.partial_probability > 0.0 && space_.dimension() > 1 &&
          rng_.Bernoulli(params_.partial_probability)) {
        if (TryPartial(path, s1, s2, i1, i2, min_gain)) {
          UpdateCumulativeLengths(path);
          vertex_pass_current = false;
          ++result.shortcuts;
          ++result.partial_shortcuts;
          idle = 0;
        }
        continue;
      }
      const double chord = space_.Distance(qa_, qb_);
      if ((s2 - s1) - chord <= min_gain) continue;
      if (!Check(qa_, qb_, false)) continue;
      // The pieces path[i1] -> qa and qb -> path[i2 + 1] lie on checked segments, but a discrete
      // checker only saw the states of the whole segments, not theirs (qa itself may fall between
      // two checked states): check them too, so every segment of the result passes the checker.
      const bool new_a = space_.DistanceSquared(qa_, path[i1]) > 0.0;
      const bool new_b = space_.DistanceSquared(qb_, path[i2 + 1]) > 0.0;
      if (new_a && !Check(path[i1], qa_, false)) continue;
      if (new_b && !Check(qb_, path[i2 + 1], true)) continue;
      // path[0..i1], qa, qb, path[i2+1..]; skip qa / qb when they coincide with a waypoint.
      scratch_.Clear();
      known_scratch_.clear();
      for (std::size_t i = 0; i <= i1; ++i)
        scratch_.Append(path[i]);
      known_scratch_.insert(known_scratch_.end(), known_.begin(),
                            known_.begin() + static_cast<std::ptrdiff_t>(i1 + 1));
      if (new_a) {
        scratch_.Append(qa_);
        known_scratch_.push_back(0);
      }
      if (new_b) {
        scratch_.Append(qb_);
        known_scratch_.push_back(0);
      }
      for (std::size_t i = i2 + 1; i < path.size(); ++i)
        scratch_.Append(path[i]);
      known_scratch_.insert(known_scratch_.end(),
                            known_.begin() + static_cast<std::ptrdiff_t>(i2 + 1), known_.end());
      std::swap(path.mutable_data(), scratch_.mutable_data());
      std::swap(known_, known_scratch_);
      UpdateCumulativeLengths(path);
      ++result.shortcuts;
      vertex_pass_current = false;
      idle = 0;
    }
  }
  if (params_.final_vertex_pass && result.shortcuts > 0 && path.size() >= 3 &&
      result.status == PlannerStatus::kExactSolution) {
    bool complete = false;
    result.greedy_removed += VertexPass(path, ptc, true, complete);
    vertex_pass_current = complete;
  }
  if (params_.remove_redundant && result.status == PlannerStatus::kExactSolution) {
    result.removed_waypoints = RemoveRedundant(path, ptc, vertex_pass_current);
  }
  result.length = PathLength(space_, path);
  result.edge_checks = edge_checks_;
  result.known_end_checks = known_end_checks_;
  return result;
}

bool ShortcutSmoother::TryPartial(Path& path, double s1, double s2, std::size_t i1, std::size_t i2,
                                  double min_gain) {
  const std::size_t dim = space_.dimension();
  // A random non-empty proper subset of the joints (all joints would be the full shortcut).
  std::size_t count = 0;
  for (std::size_t j = 0; j < dim; ++j) {
    mask_[j] = rng_.Bernoulli(0.5) ? 1 : 0;
    count += mask_[j];
  }
  if (count == 0 || count == dim) {
    std::fill(mask_.begin(), mask_.end(), 0);
    mask_[rng_.UniformIndex(dim)] = 1;
  }
  // The moved waypoints: path[k] for k in (i1, i2], its masked joints on the line qa -> qb at
  // the waypoint's arc-length fraction of [s1, s2].
  const double span = s2 - s1;
  auto moved = [&](std::size_t k, std::vector<double>& out) {
    const double t = std::clamp((cumulative_[k] - s1) / span, 0.0, 1.0);
    const ConstState w = path[k];
    for (std::size_t j = 0; j < dim; ++j)
      out[j] = mask_[j] ? qa_[j] + t * (qb_[j] - qa_[j]) : w[j];
  };
  // Candidate: path[0..i1], qa, the moved waypoints, qb, path[i2+1..], built in the scratch
  // path (capacity reserved by Smooth, so nothing is allocated here).
  scratch_.Clear();
  for (std::size_t i = 0; i <= i1; ++i)
    scratch_.Append(path[i]);
  const bool new_a = space_.DistanceSquared(qa_, path[i1]) > 0.0;
  if (new_a) scratch_.Append(qa_);
  const std::size_t first_moved = scratch_.size();
  for (std::size_t k = i1 + 1; k <= i2; ++k) {
    scratch_.Append(path[k]);
    moved(k, qc_);
    std::copy(qc_.begin(), qc_.end(), scratch_.mutable_waypoint(scratch_.size() - 1).begin());
  }
  const bool new_b = space_.DistanceSquared(qb_, path[i2 + 1]) > 0.0;
  if (new_b) scratch_.Append(qb_);
  const std::size_t last_new = scratch_.size();  // one past the last new or moved waypoint
  double length = space_.Distance(qa_, scratch_[first_moved]);
  for (std::size_t w = first_moved + 1; w < first_moved + (i2 - i1); ++w)
    length += space_.Distance(scratch_[w - 1], scratch_[w]);
  length += space_.Distance(scratch_[first_moved + (i2 - i1) - 1], qb_);
  if (span - length <= min_gain) return false;
  // Check every segment that changed: from path[i1] up to path[i2 + 1]. The cheapest to fail
  // first is unknown, so go in order (each check fails early on a blocked segment).
  const std::size_t first_changed = first_moved - (new_a ? 1 : 0);  // index of qa or moved[0]
  for (std::size_t w = first_changed; w < last_new; ++w) {
    if (!Check(scratch_[w - 1], scratch_[w], false)) return false;
  }
  if (!Check(scratch_[last_new - 1], path[i2 + 1], true)) return false;
  for (std::size_t i = i2 + 1; i < path.size(); ++i)
    scratch_.Append(path[i]);
  // Waypoints i1 + 1 .. i2 moved (new states), qa / qb are new: none is known any more.
  known_scratch_.assign(known_.begin(), known_.begin() + static_cast<std::ptrdiff_t>(i1 + 1));
  known_scratch_.resize(last_new, 0);
  known_scratch_.insert(known_scratch_.end(), known_.begin() + static_cast<std::ptrdiff_t>(i2 + 1),
                        known_.end());
  std::swap(path.mutable_data(), scratch_.mutable_data());
  std::swap(known_, known_scratch_);
  return true;
}

std::size_t ShortcutSmoother::RemoveRedundantWaypoints(Path& path,
                                                       const TerminationCondition& ptc) {
  AMBIDEX_THROW_UNLESS(path.dimension() == space_.dimension(), InputError,
                       "ShortcutSmoother: path dimension {} differs from space dimension {}",
                       path.dimension(), space_.dimension());
  return RemoveRedundant(path, ptc, false);
}

std::size_t ShortcutSmoother::RemoveRedundant(Path& path, const TerminationCondition& ptc,
                                              bool pairs_known_blocked) {
  const std::size_t dim = space_.dimension();
  auto& data = path.mutable_data();
  const std::size_t before = path.size();
  auto erase = [&](std::size_t i) {
    data.erase(data.begin() + static_cast<std::ptrdiff_t>(i * dim),
               data.begin() + static_cast<std::ptrdiff_t>((i + 1) * dim));
  };
  // Repeated waypoints first (zero-length segments).
  for (std::size_t i = 1; i < path.size();) {
    if (path.size() > 1 && space_.DistanceSquared(path[i - 1], path[i]) == 0.0) {
      erase(i);
    } else {
      ++i;
    }
  }
  // Right after a complete vertex pass, every path[i] -> path[i + 2] was checked and blocked
  // (unless a repeated waypoint was just removed, which shifts the pairs): nothing to remove.
  if (pairs_known_blocked && path.size() == before) return 0;
  for (std::size_t i = 0; i + 2 < path.size() && !ptc();) {
    if (Check(path[i], path[i + 2], true)) {
      erase(i + 1);
    } else {
      ++i;
    }
  }
  return before - path.size();
}

std::size_t ShortcutSmoother::ReduceVertices(Path& path, const TerminationCondition& ptc) {
  AMBIDEX_THROW_UNLESS(path.dimension() == space_.dimension(), InputError,
                       "ShortcutSmoother: path dimension {} differs from space dimension {}",
                       path.dimension(), space_.dimension());
  bool complete = false;
  return VertexPass(path, ptc, false, complete);
}

std::size_t ShortcutSmoother::VertexPass(Path& path, const TerminationCondition& ptc,
                                         bool use_known, bool& complete) {
  const std::size_t dim = space_.dimension();
  auto& data = path.mutable_data();
  const std::size_t before = path.size();
  use_known = use_known && known_.size() == path.size();
  std::size_t i = 0;
  for (; i + 2 < path.size() && !ptc(); ++i) {
    for (std::size_t j = path.size() - 1; j >= i + 2; --j) {
      // Two known waypoints two or more apart: the first pass already found them blocked.
      if (use_known && known_[i] && known_[j]) continue;
      if (!Check(path[i], path[j], true)) continue;
      data.erase(data.begin() + static_cast<std::ptrdiff_t>((i + 1) * dim),
                 data.begin() + static_cast<std::ptrdiff_t>(j * dim));
      if (use_known) {
        known_.erase(known_.begin() + static_cast<std::ptrdiff_t>(i + 1),
                     known_.begin() + static_cast<std::ptrdiff_t>(j));
      }
      break;
    }
  }
  complete = i + 2 >= path.size();
  return before - path.size();
}

}  // namespace ambidex::planning
