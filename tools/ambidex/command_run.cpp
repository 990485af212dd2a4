/// `ambidex run GRAPH [--process NAME] [--duration S] [--arg NAME=VALUE]... [--domain ID]`:
/// loads the plugins and the graph, validates it (exit 2 with every error), builds the
/// components of one graph process (or all of them) in this OS process, configures and
/// activates them in graph order, spins until SIGINT/SIGTERM or the duration, then deactivates
/// them and shuts them down in reverse order. Exit 0 after a clean shutdown, 1 when a component
/// failed to configure or activate.
#include <csignal>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/graph/graph_builder.hpp"
#include "framework/runtime/plugin/component_registry.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/ambidex/domain_option.hpp"
#include "tools/ambidex/graph_loading.hpp"

namespace ambidex::tools {
namespace {

struct RunOptions {
  std::string file;
  std::string process;
  double duration_s = 0;  // 0 (not given): until a signal
  std::vector<std::string> args;
  int domain = -1;  // -1: AMBIDEX_DOMAIN_ID or 0
  bool lock_step = false;
};

std::atomic<component::Runtime*> g_runtime{nullptr};

extern "C" void StopOnSignal(int) {
  if (component::Runtime* r = g_runtime.load()) r->RequestStop();
}

int RunGraph(const RunOptions& o) {
  // The registry outlives the runtime: the components' code lives in the plugins.
  plugin::ComponentRegistry registry;
  const graph::CheckedGraph g = LoadValidGraph(o.file, o.args, registry, o.process.empty());

  if (!o.process.empty() && g.model.FindProcess(o.process) == nullptr) {
    std::string known;
    for (const auto& p : g.model.processes)
      known += (known.empty() ? "" : ", ") + p.name;
    throw InputError(fmt::format("{}: no process '{}' (processes: {})", o.file, o.process, known));
  }

  component::RuntimeOptions ro;
  ro.domain_id = DomainId(o.domain);
  ro.process_name = o.process.empty() ? "ambidex" : o.process;
  ro.lock_step = o.lock_step;
  ro.security = graph::SecurityFilesOf(g.model, o.process);
  component::Runtime runtime(ro);
  const std::size_t added = graph::AddComponents(g.model, o.process, registry, runtime);
  spdlog::info("{}: {} component{} in process '{}' on domain {}{}", o.file, added,
               added == 1 ? "" : "s", ro.process_name, ro.domain_id,
               ro.security ? " (DDS Security)" : "");

  g_runtime.store(&runtime);
  struct sigaction sa {};
  sa.sa_handler = StopOnSignal;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {
  }, old_term{};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

  int code = kExitOk;
  if (!runtime.ConfigureAll() || !runtime.ActivateAll()) {
    spdlog::error("not every component could be configured and activated; shutting down");
    code = kExitFailed;
  } else {
    spdlog::info("all components active");
    if (o.duration_s > 0) {
      runtime.Spin(std::chrono::nanoseconds(static_cast<std::int64_t>(o.duration_s * 1e9)));
    } else {
      runtime.Spin();
    }
    spdlog::info("stopping");
  }
  runtime.DeactivateAll();
  runtime.ShutdownAll();
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  g_runtime.store(nullptr);
  return code;
}

void Setup(CLI::App& root, int& exit_code) {
  CLI::App* cmd = root.add_subcommand("run",
                                      "Run the components of a graph (all processes, or one with "
                                      "--process) in this OS process until "
                                      "SIGINT/SIGTERM or --duration");
  auto o = std::make_shared<RunOptions>();
  cmd->add_option("GRAPH", o->file, "the graph file (.yaml, .yml or .xml)")->required();
  cmd->add_option("--process", o->process, "run only the components of this graph process");
  cmd->add_flag("--lock-step", o->lock_step,
                "step the clock driver only when the rest of the graph is idle (RuntimeOptions::"
                "lock_step): deterministic runs, e.g. of scenes/grasp_replay.yaml");
  AddNumber(*cmd, "--duration", o->duration_s, "stop after S seconds (default: run until a signal)",
            kSeconds);
  cmd->add_option("--arg", o->args, "NAME=VALUE: set a graph argument (repeatable)")
      ->allow_extra_args(false);
  AddDomainOption(*cmd, o->domain, "DDS domain id (default: $AMBIDEX_DOMAIN_ID or 0)");
  cmd->callback([o, &exit_code] { exit_code = RunGraph(*o); });
}

}  // namespace
}  // namespace ambidex::tools

AMBIDEX_COMMAND(run, ambidex::tools::Setup);
