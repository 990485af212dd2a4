#pragma once
/// @file
/// Runs the `ambidex` command line of this build tree from a test, as a user would, and returns
/// its exit code and output, so command-line tests assert the contract (exit codes, JSON).
#include <string>

namespace ambidex::test_support {

struct ToolResult {
  int exit_code = -1;  ///< the process exit code; -1 when it did not exit normally
  std::string out;     ///< stdout (and stderr with Stderr::kMerge)
};

enum class Stderr { kDrop, kMerge };

/// Runs `<build>/bin/ambidex ARGS` through the shell (ARGS is shell syntax).
ToolResult RunAmbidex(const std::string& args, Stderr stderr_mode = Stderr::kDrop);

/// Runs a shell command line as it is (stderr goes where the line says; stdout is captured).
ToolResult RunShell(const std::string& cmd);

}  // namespace ambidex::test_support
