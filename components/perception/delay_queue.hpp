#pragma once
/// @file
/// A fixed-capacity FIFO of stamped frames that releases each frame `delay` after its stamp: the
/// processing latency of a vision system (an observation of the world at time t reaches its
/// readers at t + delay). Slots are allocated once, in the constructor, and handed out for the
/// caller to fill in place, so a frame type whose vectors keep their capacity (the perception
/// frames) makes Push/Pop allocation-free in steady state.
///
/// Why a ring of reusable slots and not std::deque<T>: a deque allocates blocks as it grows and
/// frees them as it shrinks; at 30 frames per second that would be a steady stream of
/// allocations on the camera path.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <fmt/format.h>

#include "framework/common/error.hpp"

namespace ambidex::perception {

/// Frames of type T (default-constructible, copy-assignable) in stamp order. Not thread-safe.
template <class T>
class DelayQueue final {
 public:
  using Duration = std::chrono::nanoseconds;

  /// @param capacity frames in flight at most (>= 1); when full, Push drops the oldest frame.
  /// @param delay how long after its stamp a frame becomes ready (>= 0).
  /// @param prototype every slot starts as a copy of it (e.g. with reserved vectors).
  /// @throws InputError naming the argument when capacity is 0 or delay is negative.
  DelayQueue(std::size_t capacity, Duration delay, const T& prototype = T{})
      : delay_(delay), slots_(capacity, Slot{Duration{0}, prototype}) {
    if (capacity == 0) throw InputError("delay queue: capacity must be >= 1");
    if (delay.count() < 0) {
      throw InputError(fmt::format("delay queue: delay must be >= 0 (got {} ns)", delay.count()));
    }
  }

  /// The slot for a new frame stamped `stamp`, to be filled by the caller before the next call
  /// on this queue. Keeps its previous contents (reuse its buffers). When the queue is full the
  /// oldest frame is dropped (counted by dropped()). A stamp earlier than the newest one (a clock
  /// that jumped back) first clears the queue, so frames always leave in stamp order.
  /// Does not allocate.
  T& Push(Duration stamp) {
    if (size_ > 0 && stamp < newest_) Clear();
    if (size_ == slots_.size()) {
      head_ = Next(head_);
      --size_;
      ++dropped_;
    }
    Slot& slot = slots_[(head_ + size_) % slots_.size()];
    ++size_;
    slot.stamp = stamp;
    newest_ = stamp;
    return slot.frame;
  }

  /// True when the oldest frame is due at `now` (its stamp + delay <= now).
  bool Ready(Duration now) const { return size_ > 0 && slots_[head_].stamp + delay_ <= now; }
  /// The oldest frame and its stamp. @pre !empty().
  const T& front() const { return slots_[head_].frame; }
  Duration front_stamp() const { return slots_[head_].stamp; }
  /// Removes the oldest frame (its slot is reused later). @pre !empty().
  void Pop() {
    head_ = Next(head_);
    --size_;
  }
  /// Forgets every frame (slots keep their buffers).
  void Clear() {
    head_ = 0;
    size_ = 0;
  }

  bool empty() const { return size_ == 0; }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return slots_.size(); }
  Duration delay() const { return delay_; }
  /// Frames dropped because the queue was full.
  std::uint64_t dropped() const { return dropped_; }

 private:
  struct Slot {
    Duration stamp;
    T frame;
  };
  std::size_t Next(std::size_t i) const { return (i + 1) % slots_.size(); }

  Duration delay_;
  std::vector<Slot> slots_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  Duration newest_{0};
  std::uint64_t dropped_ = 0;
};

/// The capacity a DelayQueue needs so that frames captured every `frame_period` are never
/// dropped with `delay`: ceil(delay / frame_period) + 2 (one frame being filled, one of slack
/// for a capture that runs late). @pre frame_period > 0, delay >= 0.
inline std::size_t DelayQueueCapacity(std::chrono::nanoseconds delay,
                                      std::chrono::nanoseconds frame_period) {
  const auto p = frame_period.count();
  return static_cast<std::size_t>((delay.count() + p - 1) / p) + 2;
}

}  // namespace ambidex::perception
