#pragma once
/// @file
/// Ctrl-C and SIGTERM for commands that run until stopped (`topic echo`, `record`, `replay`):
/// while a SignalScope lives, either signal sets StopRequested() instead of killing the process,
/// so that the command finishes cleanly (a recording gets its summary and footer).
#include <signal.h>

#include <atomic>

namespace ambidex::tools {

/// Set by SIGINT / SIGTERM inside a SignalScope; cleared when a scope opens.
inline std::atomic<bool>& StopRequested() {
  static std::atomic<bool> stop{false};
  return stop;
}

extern "C" inline void AmbidexStopOnSignal(int) {
  StopRequested().store(true);
}

class SignalScope {
 public:
  SignalScope() {
    StopRequested() = false;
    struct sigaction sa {};
    sa.sa_handler = AmbidexStopOnSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalScope() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalScope(const SignalScope&) = delete;
  SignalScope& operator=(const SignalScope&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace ambidex::tools
