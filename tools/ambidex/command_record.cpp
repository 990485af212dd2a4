/// `ambidex record`: records DDS topics of a running graph into an MCAP file (docs/recording.md).
#include <chrono>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "framework/common/error.hpp"
#include "framework/recording/recorder.hpp"
#include "framework/runtime/graph/graph_builder.hpp"
#include "framework/runtime/graph/graph_validator.hpp"
#include "framework/runtime/plugin/component_registry.hpp"
#include "framework/runtime/transport/participant.hpp"
#include "tools/ambidex/command.hpp"
#include "tools/ambidex/domain_option.hpp"
#include "tools/ambidex/graph_loading.hpp"
#include "tools/ambidex/number_option.hpp"
#include "tools/ambidex/plugin_message_types.hpp"
#include "tools/ambidex/signal_scope.hpp"

namespace ambidex::tools {
namespace {

struct RecordOptions {
  std::string output;
  std::vector<std::string> topics;
  bool all = false;
  std::string graph;
  std::vector<std::string> graph_args;
  int domain = -1;
  double duration_s = 0.0;
  std::string compression = "zstd";
  std::size_t chunk_size = 1 << 20;
};

/// The topics a graph's ports name, after its remaps.
std::vector<std::string> GraphTopics(const RecordOptions& o) {
  plugin::ComponentRegistry registry;
  const graph::CheckedGraph g = LoadGraphWithPlugins(o.graph, o.graph_args, registry);
  if (!g.errors.empty()) {
    for (const auto& d : g.errors)
      std::fprintf(stderr, "%s\n", d.ToString().c_str());
    throw InputError(fmt::format("{}: the graph is not valid", o.graph));
  }
  std::set<std::string> topics;
  for (const auto& e : graph::ResolveEndpoints(g.model, registry))
    topics.insert(e.topic);
  return {topics.begin(), topics.end()};
}

int Record(const RecordOptions& o) {
  recording::RecorderOptions options;
  options.all = o.all;
  options.topics = o.topics;
  if (!o.graph.empty()) {
    const auto topics = GraphTopics(o);
    options.topics.insert(options.topics.end(), topics.begin(), topics.end());
  }
  if (!options.all && options.topics.empty())
    throw InputError("record: name the topics (--topics T... or --graph GRAPH) or give --all");
  recording::mcap::Compression compression;
  if (!recording::mcap::ParseCompression(o.compression == "none" ? "" : o.compression, compression))
    throw InputError(fmt::format("--compression: '{}' is not zstd, lz4 or none", o.compression));
  options.writer.compression = compression;
  options.writer.chunk_size = o.chunk_size;
  options.writer.library = "ambidex record";

  LoadPluginMessageTypes();  // a plugin's own types are recorded too
  SignalScope signals;
  transport::Participant participant(DomainId(o.domain));
  recording::Recorder recorder(participant, o.output, options);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::nanoseconds(static_cast<std::int64_t>(o.duration_s * 1e9));
  spdlog::info("recording into {} (Ctrl-C to stop)", o.output);
  recorder.Run([&] {
    return StopRequested() || (o.duration_s > 0.0 && std::chrono::steady_clock::now() >= deadline);
  });
  recorder.Close();
  const auto& stats = recorder.statistics();
  std::fprintf(stderr, "recorded %llu messages on %zu topics into %s (%llu bytes, %u chunks)\n",
               static_cast<unsigned long long>(stats.message_count), recorder.topics().size(),
               o.output.c_str(), static_cast<unsigned long long>(recorder.bytes_written()),
               stats.chunk_count);
  return kExitOk;
}

void Setup(CLI::App& root, int& exit_code) {
  auto o = std::make_shared<RecordOptions>();
  CLI::App* cmd = root.add_subcommand(
      "record", "Record DDS topics into an MCAP file (until Ctrl-C or --duration)");
  cmd->add_option("-o,--output", o->output, "the MCAP file to write")->required();
  cmd->add_option("--topics", o->topics, "the topics to record")->expected(1, -1);
  cmd->add_flag("--all", o->all, "record every topic whose type this build knows");
  cmd->add_option("--graph", o->graph, "record the topics of this graph file");
  cmd->add_option("--arg", o->graph_args, "NAME=VALUE: an argument of --graph");
  AddDomainOption(*cmd, o->domain, "DDS domain id (default: $AMBIDEX_DOMAIN_ID or 0)");
  AddNumber(*cmd, "--duration", o->duration_s, "stop after S seconds (default: until Ctrl-C)",
            kSeconds);
  cmd->add_option("--compression", o->compression, "zstd (default), lz4 or none");
  AddNumber(*cmd, "--chunk-size", o->chunk_size,
            "uncompressed bytes per chunk (default 1 MiB): at most this much is lost in a crash",
            InRange<std::size_t>(1024, std::size_t{1} << 30));
  cmd->callback([o, &exit_code] { exit_code = Record(*o); });
}

}  // namespace
}  // namespace ambidex::tools

AMBIDEX_COMMAND(record, ambidex::tools::Setup);
