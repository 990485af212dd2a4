#include "components/motion_planning/path.hpp"

#include <algorithm>

#include "framework/common/check.hpp"

namespace ambidex::planning {

void Path::Append(ConstState q) {
  AMBIDEX_ASSERT(q.size() == dimension_);
  data_.insert(data_.end(), q.begin(), q.end());
}

void Path::Reverse() {
  const std::size_t n = size();
  for (std::size_t i = 0; i < n / 2; ++i) {
    std::swap_ranges(data_.begin() + i * dimension_, data_.begin() + (i + 1) * dimension_,
                     data_.begin() + (n - 1 - i) * dimension_);
  }
}

double PathLength(const StateSpace& space, const Path& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    length += space.Distance(path[i - 1], path[i]);
  return length;
}

}  // namespace ambidex::planning
