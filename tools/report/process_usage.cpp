#include "tools/report/process_usage.hpp"

#include <filesystem>
#include <fstream>
#include <string>

namespace ambidex::report {

ProcessUsage CurrentProcessUsage() {
  ProcessUsage u;
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) u.rss_kb = std::stoll(line.substr(6));
    if (line.rfind("Threads:", 0) == 0) u.threads = std::stoi(line.substr(8));
  }
  std::error_code ec;
  int fds = 0;
  for (auto it = std::filesystem::directory_iterator("/proc/self/fd", ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
    ++fds;
  if (!ec) u.fds = fds - 1;  // the iterator's own descriptor
  return u;
}

}  // namespace ambidex::report
