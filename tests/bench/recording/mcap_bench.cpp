// What recording costs per message and what reading a recording gives per second: Writer::Write
// (chunking, indexing, and each chunk's compression and write amortized over its messages) and
// Reader::Scan (decompression, CRC, record parsing), for MCAP's three compressions, on messages
// shaped like a 26-joint JointState (a few hundred bytes whose doubles change a little per step).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "framework/recording/mcap/reader.hpp"
#include "framework/recording/mcap/writer.hpp"

namespace ambidex::recording::mcap {
namespace {

constexpr int kJoints = 26;

/// Message i: a 4-byte header, a name table that repeats and positions that drift.
std::vector<std::uint8_t> JointStateLike(int i) {
  std::vector<std::uint8_t> out(4 + 12 * kJoints + 8 * kJoints, 0);
  for (int j = 0; j < kJoints; ++j)
    std::memcpy(out.data() + 4 + 12 * j, "joint_name_", 11);
  for (int j = 0; j < kJoints; ++j) {
    const double q = std::sin(0.001 * i + j);
    std::memcpy(out.data() + 4 + 12 * kJoints + 8 * j, &q, sizeof q);
  }
  return out;
}

const std::string kPath = "/tmp/ambidex_mcap_bench.mcap";

void BM_Write(benchmark::State& state) {
  WriterOptions options;
  options.compression = static_cast<Compression>(state.range(0));
  Writer writer(kPath, options);
  const std::uint8_t idl[] = {'x'};
  const auto channel =
      writer.AddChannel(writer.AddSchema("m::JointState", "omgidl", idl), "js", "cdr");
  std::vector<std::vector<std::uint8_t>> messages;
  for (int i = 0; i < 1000; ++i)
    messages.push_back(JointStateLike(i));
  std::uint64_t t = 0;
  for (auto _ : state) {
    const auto& m = messages[t % messages.size()];
    writer.Write({channel, static_cast<std::uint32_t>(t), t, t, m});
    ++t;
  }
  writer.Close();
  state.SetItemsProcessed(static_cast<std::int64_t>(t));
  state.counters["stored_bytes_per_message"] =
      static_cast<double>(writer.bytes_written()) / static_cast<double>(t);
}
BENCHMARK(BM_Write)->Arg(0)->Arg(1)->Arg(2)->ArgName("compression");  // none, zstd, lz4

void BM_Scan(benchmark::State& state) {
  constexpr int kMessages = 20000;
  {
    WriterOptions options;
    options.compression = static_cast<Compression>(state.range(0));
    Writer writer(kPath, options);
    const std::uint8_t idl[] = {'x'};
    const auto channel =
        writer.AddChannel(writer.AddSchema("m::JointState", "omgidl", idl), "js", "cdr");
    for (int i = 0; i < kMessages; ++i) {
      const auto m = JointStateLike(i);
      writer.Write({channel, static_cast<std::uint32_t>(i), static_cast<std::uint64_t>(i),
                    static_cast<std::uint64_t>(i), m});
    }
  }
  const Reader reader(kPath);
  std::uint64_t bytes = 0;
  Reader::Visitor visitor;
  visitor.message = [&](const MessageView& m) { bytes += m.data.size(); };
  for (auto _ : state)
    benchmark::DoNotOptimize(reader.Scan(visitor));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * kMessages);
  benchmark::DoNotOptimize(bytes);
}
BENCHMARK(BM_Scan)->Arg(0)->Arg(1)->Arg(2)->ArgName("compression")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ambidex::recording::mcap
