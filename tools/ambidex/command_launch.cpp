/// `ambidex launch GRAPH [--duration S] [--arg NAME=VALUE]... [--domain ID]`: validates the
/// graph, then starts
/// every graph process as its own OS process (`ambidex run GRAPH --process NAME`, in its own
/// process group so that a terminal's Ctrl-C reaches only launch, and killed when launch dies),
/// forwards each child's output line by line prefixed with `[name] `, and supervises them: a
/// process that exits non-zero or is killed is restarted when its policy is `on-failure`, at most
/// `max_restarts` times, each time after the delay of its RestartBackoff (0.2 s doubling to 5 s).
/// On SIGINT/SIGTERM, or after --duration S, the children are stopped in reverse start order
/// (SIGTERM, SIGKILL after 5 s).
/// launch exits, after a stop or when every child has ended by itself, with 0 when the last run
/// of every process exited with code 0, else 1: a process that had to be killed, that failed for
/// good, or that was waiting for its restart makes the stop unclean.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "framework/runtime/graph/graph_builder.hpp"
#include "framework/runtime/plugin/component_registry.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/ambidex/domain_option.hpp"
#include "tools/ambidex/graph_loading.hpp"
#include "tools/ambidex/number_option.hpp"
#include "tools/ambidex/restart_backoff.hpp"

namespace ambidex::tools {
namespace {

struct LaunchOptions {
  std::string file;
  std::vector<std::string> args;
  int domain = -1;
  double duration_s = 0;  // 0 (not given): until a signal or until every process has ended
};

volatile sig_atomic_t g_stop = 0;
extern "C" void LaunchStopOnSignal(int) {
  g_stop = 1;
}

struct Child {
  const graph::ProcessDecl* decl = nullptr;
  pid_t pid = -1;
  int out_fd = -1;  // read end of the child's stdout+stderr
  std::string partial;
  int restarts = 0;
  bool running = false;
  int last_status = 0;  ///< of the last run (a wait status)
  std::chrono::steady_clock::time_point started;
  RestartBackoff backoff;
  std::optional<std::chrono::steady_clock::time_point> restart_at;  ///< a restart is due then
};

bool ExitedZero(int status) {
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

std::string SelfExe() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) throw Error("cannot find the ambidex executable (/proc/self/exe)");
  return std::string(buf, static_cast<std::size_t>(n));
}

void Forward(Child& c, bool flush) {
  std::size_t pos;
  while ((pos = c.partial.find('\n')) != std::string::npos) {
    std::fprintf(stderr, "[%s] %s\n", c.decl->name.c_str(), c.partial.substr(0, pos).c_str());
    c.partial.erase(0, pos + 1);
  }
  if (flush && !c.partial.empty()) {
    std::fprintf(stderr, "[%s] %s\n", c.decl->name.c_str(), c.partial.c_str());
    c.partial.clear();
  }
}

void Drain(Child& c) {
  if (c.out_fd < 0) return;
  char buf[4096];
  while (true) {
    const ssize_t n = ::read(c.out_fd, buf, sizeof(buf));
    if (n > 0) {
      c.partial.append(buf, static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0 || (errno != EINTR && errno != EAGAIN)) {
      ::close(c.out_fd);
      c.out_fd = -1;
      Forward(c, true);
    }
    break;
  }
  Forward(c, false);
}

void Start(Child& c, const std::vector<std::string>& argv) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw Error(fmt::format("pipe: {}", std::strerror(errno)));
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw Error(fmt::format("fork: {}", std::strerror(errno)));
  if (pid == 0) {
    // A child in its own process group is not reached by a signal to launch's group: without
    // this, a launch that is killed (SIGKILL, a crash) leaves its processes running on the
    // domain, with every descriptor they inherited.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // launch died before prctl
    ::setpgid(0, 0);
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    std::vector<char*> args;
    for (const auto& a : argv)
      args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    std::fprintf(stderr, "exec %s: %s\n", args[0], std::strerror(errno));
    ::_exit(127);
  }
  ::close(fds[1]);
  ::fcntl(fds[0], F_SETFL, O_NONBLOCK);
  c.pid = pid;
  c.out_fd = fds[0];
  c.running = true;
  c.started = std::chrono::steady_clock::now();
  spdlog::info("launch: started process '{}' (pid {})", c.decl->name, pid);
}

std::string DescribeStatus(int status) {
  if (WIFEXITED(status)) return fmt::format("exited with code {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return fmt::format("was killed by signal {}", WTERMSIG(status));
  return "ended";
}

// SIGTERM, wait up to 5 s (forwarding output), then SIGKILL.
void Stop(Child& c) {
  if (!c.running) return;
  ::kill(c.pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (true) {
    Drain(c);
    int status = 0;
    const pid_t r = ::waitpid(c.pid, &status, WNOHANG);
    if (r == c.pid) {
      c.running = false;
      c.last_status = status;
      break;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      spdlog::error("launch: process '{}' did not stop within 5 s; killing it", c.decl->name);
      ::kill(c.pid, SIGKILL);
      ::waitpid(c.pid, &status, 0);
      c.running = false;
      c.last_status = status;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  Drain(c);
  spdlog::info("launch: process '{}' stopped ({})", c.decl->name, DescribeStatus(c.last_status));
}

using Argv = std::vector<std::string>;

/// One supervision step of `c`: starts it when its restart is due, reaps it when it has ended,
/// and schedules its restart by its policy. Returns whether it is still running or will be.
bool Supervise(Child& c, const Argv& argv) {
  const auto now = std::chrono::steady_clock::now();
  if (c.restart_at && now >= *c.restart_at) {
    c.restart_at.reset();
    Start(c, argv);
  }
  if (!c.running) return c.restart_at.has_value();
  int status = 0;
  if (::waitpid(c.pid, &status, WNOHANG) != c.pid) return true;
  Drain(c);
  c.running = false;
  c.last_status = status;
  const std::string why = DescribeStatus(status);
  if (ExitedZero(status)) {
    spdlog::info("launch: process '{}' {}", c.decl->name, why);
    return false;
  }
  if (c.decl->restart != graph::RestartPolicy::kOnFailure) {
    spdlog::error("launch: process '{}' {} (restart policy: never)", c.decl->name, why);
    return false;
  }
  if (c.restarts >= c.decl->max_restarts) {
    spdlog::error("launch: process '{}' {} (gave up after {} restarts)", c.decl->name, why,
                  c.restarts);
    return false;
  }
  ++c.restarts;
  const std::chrono::milliseconds delay = c.backoff.Next(now - c.started);
  spdlog::warn("launch: process '{}' {}; restarting in {:.1f} s ({} of {})", c.decl->name, why,
               std::chrono::duration<double>(delay).count(), c.restarts, c.decl->max_restarts);
  if (c.out_fd >= 0) {
    ::close(c.out_fd);
    c.out_fd = -1;
  }
  c.restart_at = now + delay;
  return true;
}

/// kExitOk when the last run of every child exited with code 0, else kExitFailed (naming them).
int ExitCodeOf(const std::vector<Child>& children) {
  std::string unclean;
  for (const Child& c : children) {
    if (!ExitedZero(c.last_status))
      unclean += fmt::format("{}'{}' {}", unclean.empty() ? "" : ", ", c.decl->name,
                             DescribeStatus(c.last_status));
  }
  if (unclean.empty()) return kExitOk;
  spdlog::error("launch: not every process ended cleanly: {}", unclean);
  return kExitFailed;
}

int RunLaunch(const LaunchOptions& o) {
  DomainId(o.domain);  // a bad $AMBIDEX_DOMAIN_ID is bad input here, not in every child
  graph::CheckedGraph g;
  {
    plugin::ComponentRegistry registry;
    g = LoadValidGraph(o.file, o.args, registry);
  }

  const std::string exe = SelfExe();
  std::vector<Child> children(g.model.processes.size());
  auto argv_of = [&](const Child& c) {
    Argv argv{exe, "run", o.file, "--process", c.decl->name};
    for (const auto& a : o.args)
      argv.insert(argv.end(), {"--arg", a});
    if (o.domain >= 0) argv.insert(argv.end(), {"--domain", std::to_string(o.domain)});
    return argv;
  };

  struct sigaction sa {};
  sa.sa_handler = LaunchStopOnSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  g_stop = 0;

  for (std::size_t i = 0; i < children.size(); ++i) {
    children[i].decl = &g.model.processes[i];
    Start(children[i], argv_of(children[i]));
  }

  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::nanoseconds(static_cast<std::int64_t>(o.duration_s * 1e9));
  while (!g_stop) {
    if (o.duration_s > 0 && std::chrono::steady_clock::now() >= deadline) {
      spdlog::info("launch: --duration {} s has passed", o.duration_s);
      break;
    }
    std::vector<pollfd> fds;
    for (auto& c : children)
      if (c.out_fd >= 0) fds.push_back({c.out_fd, POLLIN, 0});
    ::poll(fds.data(), fds.size(), 50);
    bool any_active = false;
    for (auto& c : children) {
      Drain(c);
      any_active = Supervise(c, argv_of(c)) || any_active;
    }
    if (!any_active) return ExitCodeOf(children);
  }
  spdlog::info("launch: stopping {} processes in reverse order", children.size());
  for (auto it = children.rbegin(); it != children.rend(); ++it)
    Stop(*it);
  return ExitCodeOf(children);
}

void Setup(CLI::App& root, int& exit_code) {
  CLI::App* cmd = root.add_subcommand(
      "launch",
      "Start every process of a graph as its own OS process (ambidex run --process), supervise and "
      "restart "
      "them by their policy, forward their logs; Ctrl-C stops all in reverse order");
  auto o = std::make_shared<LaunchOptions>();
  cmd->add_option("GRAPH", o->file, "the graph file (.yaml, .yml or .xml)")->required();
  cmd->add_option("--arg", o->args, "NAME=VALUE: set a graph argument (repeatable)")
      ->allow_extra_args(false);
  AddNumber(*cmd, "--duration", o->duration_s,
            "stop every process after S seconds (default: until a signal)", kSeconds);
  AddDomainOption(*cmd, o->domain,
                  "DDS domain id passed to every process (default: $AMBIDEX_DOMAIN_ID or 0)");
  cmd->callback([o, &exit_code] { exit_code = RunLaunch(*o); });
}

}  // namespace
}  // namespace ambidex::tools

AMBIDEX_COMMAND(launch, ambidex::tools::Setup);
