#pragma once
/// @file
/// Long work (a planning query) run in the runtime's TBB arena, with cooperative cancellation.
/// The work polls CancelToken::cancelled() (a planner reacts within a fraction of a millisecond)
/// or passes token.context() to TBB algorithms so that they stop too.
#include <atomic>
#include <condition_variable>
#include <mutex>

#include <oneapi/tbb/task_group.h>

namespace ambidex::component {

/// What a running job sees: whether it should stop.
class CancelToken {
 public:
  explicit CancelToken(oneapi::tbb::task_group_context& context) : context_(&context) {}
  bool cancelled() const { return context_->is_group_execution_cancelled(); }
  /// For tbb::parallel_for(range, body, token.context()): cancelling the job cancels those too.
  oneapi::tbb::task_group_context& context() const { return *context_; }

 private:
  oneapi::tbb::task_group_context* context_;
};

/// A handle to one submitted job. Thread-safe.
class AsyncJob {
 public:
  /// Asks the job to stop (sets the cancellation flag that CancelToken reports).
  void Cancel() { context_.cancel_group_execution(); }
  bool cancelled() const { return context_.is_group_execution_cancelled(); }

  bool done() const { return done_.load(); }
  /// Blocks until the job has finished (its work returned or threw).
  void Wait() {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [this] { return done_.load(); });
  }

  // Used by the runtime.
  CancelToken token() { return CancelToken(context_); }
  void MarkDone() {
    {
      std::lock_guard lock(mutex_);
      done_ = true;
    }
    cv_.notify_all();
  }

 private:
  mutable oneapi::tbb::task_group_context context_;  // is_group_execution_cancelled is non-const
  std::atomic<bool> done_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
};

}  // namespace ambidex::component
