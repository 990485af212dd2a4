/// `ambidex replay`: republishes an MCAP recording onto DDS (docs/recording.md).
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "framework/recording/player.hpp"
#include "framework/runtime/transport/participant.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/ambidex/domain_option.hpp"
#include "tools/ambidex/number_option.hpp"
#include "tools/ambidex/plugin_message_types.hpp"
#include "tools/ambidex/signal_scope.hpp"

namespace ambidex::tools {
namespace {

struct ReplayOptions {
  std::string file;
  double rate = 1.0;
  std::vector<std::string> topics;
  bool loop = false;
  int domain = -1;
  int wait_readers = 0;
  double wait_s = 5.0;
};

int Replay(const ReplayOptions& o) {
  SignalScope signals;
  transport::Participant participant(DomainId(o.domain));
  LoadPluginMessageTypes();  // a plugin's own types are replayed too
  recording::Player player(participant, o.file, {o.rate, o.topics, o.loop});
  if (o.wait_readers > 0 &&
      !player.WaitForReaders(static_cast<std::uint32_t>(o.wait_readers),
                             std::chrono::nanoseconds(static_cast<std::int64_t>(o.wait_s * 1e9)))) {
    std::fprintf(stderr, "replay: not every topic had %d reader(s) within %.1f s\n", o.wait_readers,
                 o.wait_s);
    return kExitFailed;
  }
  const auto start = std::chrono::steady_clock::now();
  const std::uint64_t published = player.Play([] { return StopRequested().load(); });
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "replayed %llu of %zu messages on %zu topics in %.3f s (%.0f messages/s)\n",
               static_cast<unsigned long long>(published), player.message_count(),
               player.topics().size(), wall_s,
               wall_s > 0 ? static_cast<double>(published) / wall_s : 0.0);
  return kExitOk;
}

void Setup(CLI::App& root, int& exit_code) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* cmd = root.add_subcommand("replay", "Republish an MCAP recording onto DDS");
  cmd->add_option("FILE", o->file, "the MCAP file")->required();
  AddNumber(*cmd, "--rate", o->rate,
            "speed factor on the recorded timing (default 1; 0 = as fast as possible)",
            InRange(0.0, 1e6));
  cmd->add_option("--topics", o->topics, "replay only these topics")->expected(1, -1);
  cmd->add_flag("--loop", o->loop, "start again at the end, until Ctrl-C");
  AddDomainOption(*cmd, o->domain, "DDS domain id (default: $AMBIDEX_DOMAIN_ID or 0)");
  AddNumber(*cmd, "--wait-readers", o->wait_readers,
            "before playing, wait until every topic has N readers (default 0: do not wait)",
            InRange(0, 1000));
  AddNumber(*cmd, "--wait", o->wait_s, "seconds --wait-readers waits (default 5)", kSeconds);
  cmd->callback([o, &exit_code] { exit_code = Replay(*o); });
}

}  // namespace
}  // namespace ambidex::tools

AMBIDEX_COMMAND(replay, ambidex::tools::Setup);
