/// The `ambidex` command line: one executable, one subcommand per file (see command.hpp).
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "framework/common/error.hpp"
#include "framework/runtime/graph/graph_model.hpp"
#include "tools/ambidex/command.hpp"

namespace ambidex::tools {
namespace {
std::map<std::string, CommandSetup>& Registry() {
  static std::map<std::string, CommandSetup> registry;
  return registry;
}

constexpr std::string_view kToolLogger = "ambidex";

/// The %* flag: "[NAME] " for a component's logger (named after the component), nothing for the
/// tool's own lines, so that every line of a graph says which component wrote it.
class ComponentNameFlag final : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&,
              spdlog::memory_buf_t& dest) override {
    const std::string_view name(msg.logger_name.data(), msg.logger_name.size());
    if (name == kToolLogger || name.empty()) return;
    dest.push_back('[');
    dest.append(name.data(), name.data() + name.size());
    dest.append(std::string_view("] "));
  }
  std::unique_ptr<custom_flag_formatter> clone() const override {
    return std::make_unique<ComponentNameFlag>();
  }
};
}  // namespace

bool RegisterCommand(const char* name, CommandSetup setup) {
  Registry().emplace(name, setup);
  return true;
}
}  // namespace ambidex::tools

int main(int argc, char** argv) {
  using namespace ambidex::tools;
  // Logs go to stderr; stdout is reserved for results (JSON with --json).
  spdlog::set_default_logger(spdlog::stderr_color_mt(std::string(kToolLogger)));
  auto formatter = std::make_unique<spdlog::pattern_formatter>();
  formatter->add_flag<ComponentNameFlag>('*').set_pattern("[%H:%M:%S.%e] [%^%l%$] %*%v");
  spdlog::set_formatter(std::move(formatter));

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
  } catch (const ambidex::graph::GraphError& e) {
    // Its lines already read "FILE:LINE:COL: error: ...": printed as they are, once.
    std::fprintf(stderr, "%s\n", e.what());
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
