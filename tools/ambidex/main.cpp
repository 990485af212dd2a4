/// The `ambidex` command line: one executable, one subcommand per file (see command.hpp).
#include <cstdio>
#include <map>
#include <string>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "framework/common/error.hpp"
#include "tools/ambidex/command.hpp"

namespace ambidex::tools {
namespace {
std::map<std::string, CommandSetup>& Registry() {
  static std::map<std::string, CommandSetup> registry;
  return registry;
}
}  // namespace

bool RegisterCommand(const char* name, CommandSetup setup) {
  Registry().emplace(name, setup);
  return true;
}
}  // namespace ambidex::tools

int main(int argc, char** argv) {
  using namespace ambidex::tools;
  // Logs go to stderr; stdout is reserved for results (JSON with --json).
  spdlog::set_default_logger(spdlog::stderr_color_mt("ambidex"));
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");

  CLI::App app{"Ambidex: plan and execute grasping motions on a humanoid robot"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ambidex 0.1.0");
  int exit_code = kExitOk;
  for (const auto& [name, setup] : Registry())
    setup(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  } catch (const ambidex::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitFailed;
  }
  return exit_code;
}
