#pragma once
/// @file
/// A child OS process for system tests: started with fork/exec, its stdout and stderr captured
/// in a log file, killed when the handle is destroyed (and, through PR_SET_PDEATHSIG, when the
/// test process itself dies), so a failing or crashing test never leaves processes behind.
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <sys/types.h>

namespace ambidex::testing {

class Process final {
 public:
  /// Starts argv[0] (searched in PATH when it has no '/') with argv and the current environment
  /// plus `env`; output goes to `log_file`.
  /// @throws Error when the process cannot be started (the exec failure is in the log).
  Process(std::string name, std::vector<std::string> argv,
          const std::map<std::string, std::string>& env, std::string log_file);
  /// Terminate(): SIGTERM, then SIGKILL after 3 s.
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }
  /// True until the process has exited (reaps it when it has).
  bool Running();
  /// Waits for the exit; returns the exit code (128 + N when killed by signal N), or nullopt on
  /// timeout.
  std::optional<int> Wait(std::chrono::nanoseconds timeout);
  /// Sends `signal` (a no-op after the exit).
  void Signal(int signal);
  /// SIGTERM, wait up to `grace`, then SIGKILL; returns the exit code.
  int Terminate(std::chrono::nanoseconds grace = std::chrono::seconds(3));
  /// The exit code once exited.
  std::optional<int> exit_code() const { return exit_code_; }
  /// Everything the process wrote to stdout and stderr so far.
  std::string Output() const;
  const std::string& log_file() const { return log_file_; }
  /// The pids of this process's children whose command line contains `needle` (from /proc):
  /// how a test finds the process a launcher started, to kill it.
  std::vector<pid_t> ChildrenMatching(const std::string& needle) const;

 private:
  std::string name_;
  std::string log_file_;
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
};

}  // namespace ambidex::testing
