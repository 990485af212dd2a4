#pragma once
/// @file
/// What this process holds now: resident memory, open file descriptors and threads, read from
/// /proc/self. A sweep records it after every run, so that a long sweep in one process is a soak
/// test: a leak shows as growth from run to run.
#include <cstdint>

namespace ambidex::report {

struct ProcessUsage {
  std::int64_t rss_kb = -1;  ///< VmRSS; -1 when /proc cannot be read
  int fds = -1;              ///< entries of /proc/self/fd
  int threads = -1;          ///< Threads of /proc/self/status
};

/// This process's usage now.
ProcessUsage CurrentProcessUsage();

}  // namespace ambidex::report
