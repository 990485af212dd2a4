#pragma once
/// @file
/// A piecewise-linear C-space path: waypoints stored back to back in one flat std::vector<double>
/// (cache friendly, one allocation, trivially copied into a result message).
#include <cstddef>
#include <span>
#include <vector>

#include "components/motion_planning/state_space.hpp"

namespace ambidex::planning {

/// A sequence of waypoints of a fixed dimension; consecutive waypoints are joined by straight
/// segments.
class Path final {
 public:
  /// An empty path of `dimension` coordinates per waypoint.
  explicit Path(std::size_t dimension = 0) : dimension_(dimension) {}

  std::size_t dimension() const { return dimension_; }
  /// The number of waypoints.
  std::size_t size() const { return dimension_ == 0 ? 0 : data_.size() / dimension_; }
  bool empty() const { return data_.empty(); }

  /// Waypoint i. @pre i < size().
  ConstState operator[](std::size_t i) const { return {data_.data() + i * dimension_, dimension_}; }
  MutableState mutable_waypoint(std::size_t i) {
    return {data_.data() + i * dimension_, dimension_};
  }
  ConstState front() const { return (*this)[0]; }
  ConstState back() const { return (*this)[size() - 1]; }

  /// Appends a waypoint. @pre q.size() == dimension().
  void Append(ConstState q);
  /// Removes every waypoint (keeps the capacity).
  void Clear() { data_.clear(); }
  /// Reserves room for `waypoints` waypoints.
  void Reserve(std::size_t waypoints) { data_.reserve(waypoints * dimension_); }
  /// Reverses the order of the waypoints.
  void Reverse();

  /// All coordinates, waypoint after waypoint.
  const std::vector<double>& data() const { return data_; }
  std::vector<double>& mutable_data() { return data_; }

 private:
  std::size_t dimension_;
  std::vector<double> data_;
};

/// The sum of the metric lengths of the segments of `path` in `space`.
double PathLength(const StateSpace& space, const Path& path);

}  // namespace ambidex::planning
