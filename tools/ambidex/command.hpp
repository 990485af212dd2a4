#pragma once
/// @file
/// How a subcommand of `ambidex` registers itself: one file `command_<name>.cpp` per command (or
/// command family) ends with AMBIDEX_COMMAND(name, Setup). Setup adds the CLI11 subcommand and
/// a callback that stores the exit code: 0 success, 1 the job ran but failed, 2 bad input.
/// Throwing ambidex::InputError from a callback also gives exit code 2 with the message on stderr;
/// any other exception gives 1. Numeric options are added with AddNumber (number_option.hpp),
/// which declares their range, and `--domain` with AddDomainOption (domain_option.hpp).
#include <CLI/CLI.hpp>

namespace ambidex::tools {

/// Exit codes of the command-line contract (docs/cli.md).
enum ExitCode : int { kExitOk = 0, kExitFailed = 1, kExitBadInput = 2 };

/// Adds a subcommand to `root`; its callback writes the command's exit code into `exit_code`.
using CommandSetup = void (*)(CLI::App& root, int& exit_code);

/// Records a command; returns true so it can initialise a static. Commands are added in name order.
bool RegisterCommand(const char* name, CommandSetup setup);

}  // namespace ambidex::tools

#define AMBIDEX_COMMAND(name, setup)                                     \
  [[maybe_unused]] static const bool ambidex_command_registered_##name = \
      ::ambidex::tools::RegisterCommand(#name, setup)
