#include "tests/support/run_tool.hpp"

#include <sys/wait.h>

#include <cstdio>

namespace ambidex::test_support {

ToolResult RunAmbidex(const std::string& args, Stderr stderr_mode) {
  return RunShell(AMBIDEX_BINARY_DIR "/bin/ambidex " + args +
                  (stderr_mode == Stderr::kMerge ? " 2>&1" : " 2>/dev/null"));
}

ToolResult RunShell(const std::string& cmd) {
  ToolResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;)
    r.out.append(buffer, n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace ambidex::test_support
