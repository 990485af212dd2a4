// Benchmarks of the plugin loader and the graph front end (issue 2 targets: plugin load
// <= 1 ms; parse + validate a 200-component graph <= 20 ms). Run with repetitions and read the
// medians:  graph_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <unistd.h>

#include "framework/runtime/executor/runtime.hpp"
#include "framework/runtime/graph/graph_builder.hpp"
#include "framework/runtime/plugin/component_registry.hpp"
#include "framework/runtime/transport/participant.hpp"

namespace {

namespace fs = std::filesystem;
using ambidex::plugin::ComponentRegistry;

const fs::path kExamplePlugin = fs::path(AMBIDEX_BINARY_DIR) / "plugins" / "libambidex_example.so";

// dlopen + entry point + schema extraction (one construction per type); unload not timed.
void BM_PluginLoad(benchmark::State& state) {
  for (auto _ : state) {
    auto registry = std::make_unique<ComponentRegistry>();
    registry->LoadPlugin(kExamplePlugin);
    benchmark::DoNotOptimize(registry->Find("example::Talker"));
    state.PauseTiming();
    registry.reset();  // dlclose: the next iteration loads from scratch
    state.ResumeTiming();
  }
}
BENCHMARK(BM_PluginLoad)->Unit(benchmark::kMicrosecond);

// A graph of `n` components (n/2 talker/listener pairs, each pair on its own topic) over 4
// processes, with an argument, parameters and remaps on every component.
std::string MakeYaml(int n) {
  std::string s = "args:\n  rate: {default: 100.0}\nprocesses:\n";
  for (int p = 0; p < 4; ++p) {
    s += fmt::format("  - name: p{}\n    components:\n", p);
    for (int i = p; i < n / 2; i += 4) {
      s += fmt::format(
          "      - {{type: example::Talker, name: talker_{0}, parameters: {{rate_hz: $(arg rate), "
          "max_count: 10}}, "
          "remaps: {{out: topic_{0}}}}}\n"
          "      - {{type: example::Listener, name: listener_{0}, parameters: {{expected_rate_hz: "
          "$(arg rate)}}, "
          "remaps: {{in: topic_{0}}}}}\n",
          i);
    }
  }
  return s;
}

std::string MakeXml(int n) {
  std::string s = "<graph>\n  <arg name=\"rate\" default=\"100.0\"/>\n";
  for (int p = 0; p < 4; ++p) {
    s += fmt::format("  <process name=\"p{}\">\n", p);
    for (int i = p; i < n / 2; i += 4) {
      s += fmt::format(
          "    <component type=\"example::Talker\" name=\"talker_{0}\"><param name=\"rate_hz\" "
          "value=\"$(arg rate)\"/>"
          "<param name=\"max_count\" value=\"10\"/><remap from=\"out\" "
          "to=\"topic_{0}\"/></component>\n"
          "    <component type=\"example::Listener\" name=\"listener_{0}\"><param "
          "name=\"expected_rate_hz\" "
          "value=\"$(arg rate)\"/><remap from=\"in\" to=\"topic_{0}\"/></component>\n",
          i);
    }
    s += "  </process>\n";
  }
  return s + "</graph>\n";
}

void ParseAndValidate(benchmark::State& state, const std::string& ext) {
  const int n = static_cast<int>(state.range(0));
  const fs::path file =
      fs::temp_directory_path() / fmt::format("ambidex_bench_{}_{}.{}", ::getpid(), n, ext);
  std::ofstream(file) << (ext == "yaml" ? MakeYaml(n) : MakeXml(n));
  ComponentRegistry registry;
  registry.LoadPlugin(kExamplePlugin);
  for (auto _ : state) {
    const ambidex::graph::CheckedGraph g = ambidex::graph::LoadAndValidate(file, {}, registry);
    if (!g.errors.empty() || g.model.AllComponents().size() != static_cast<std::size_t>(n)) {
      state.SkipWithError(g.errors.empty() ? "wrong component count"
                                           : g.errors[0].ToString().c_str());
      break;
    }
    benchmark::DoNotOptimize(g);
  }
  fs::remove(file);
  state.SetItemsProcessed(state.iterations() * n);
}

void BM_ParseValidateYaml(benchmark::State& state) {
  ParseAndValidate(state, "yaml");
}
void BM_ParseValidateXml(benchmark::State& state) {
  ParseAndValidate(state, "xml");
}
BENCHMARK(BM_ParseValidateYaml)->Arg(200)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ParseValidateXml)->Arg(200)->Unit(benchmark::kMillisecond);

// What `ambidex run` does from a loaded registry to "all components active" for a 10-component
// graph (5 talker/listener pairs): parse + validate, participant, construct, configure
// (DDS readers and writers), activate. Issue 2 target: <= 50 ms. Teardown is not timed.
void BM_RunStartup10(benchmark::State& state) {
  ::setenv("CYCLONEDDS_URI", "file://" AMBIDEX_SOURCE_DIR "/tests/dds/loopback.xml", 0);
  const auto lease = ambidex::transport::DomainLease::Acquire();
  const fs::path file =
      fs::temp_directory_path() / fmt::format("ambidex_bench_startup_{}.yaml", ::getpid());
  std::ofstream(file) << MakeYaml(10);
  ComponentRegistry registry;
  registry.LoadPlugin(kExamplePlugin);
  for (auto _ : state) {
    const ambidex::graph::CheckedGraph g = ambidex::graph::LoadAndValidate(file, {}, registry);
    ambidex::component::RuntimeOptions options;
    options.domain_id = lease.id();
    auto runtime = std::make_unique<ambidex::component::Runtime>(options);
    ambidex::graph::AddComponents(g.model, "", registry, *runtime);
    if (!runtime->ConfigureAll() || !runtime->ActivateAll()) {
      state.SkipWithError("configure/activate failed");
      break;
    }
    state.PauseTiming();
    runtime->DeactivateAll();
    runtime->ShutdownAll();
    runtime.reset();
    state.ResumeTiming();
  }
  fs::remove(file);
}
BENCHMARK(BM_RunStartup10)->Unit(benchmark::kMillisecond);

}  // namespace
