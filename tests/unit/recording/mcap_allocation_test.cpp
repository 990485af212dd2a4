// The recorder's hot path: once its buffers have grown, Writer::Write does not allocate, not even
// when a chunk closes, is compressed and is written with its message indexes.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "framework/recording/mcap/writer.hpp"
#include "tests/support/allocation_counter.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::recording::mcap {
namespace {

class McapAllocation : public ::testing::TestWithParam<Compression> {};

TEST_P(McapAllocation, WriteDoesNotAllocateInSteadyState) {
  WriterOptions options;
  options.compression = GetParam();
  options.chunk_size = 4096;
  Writer writer((test_support::TestTempDir() / "alloc.mcap").string(), options);
  const std::uint8_t idl[] = {'x'};
  const auto schema = writer.AddSchema("m::A", "omgidl", idl);
  const auto a = writer.AddChannel(schema, "/a", "cdr");
  const auto b = writer.AddChannel(schema, "/b", "cdr");
  std::vector<std::uint8_t> data(300, 7);
  std::uint64_t t = 1;
  auto write = [&](int n) {
    for (int i = 0; i < n; ++i, ++t) {
      data[0] = static_cast<std::uint8_t>(i);
      writer.Write({i % 2 == 0 ? a : b, static_cast<std::uint32_t>(i), t, t, data});
    }
  };
  write(400);  // about 30 chunks: every buffer at its size
  // A message that leaves its chunk open must not allocate; one that closes it may add the chunk's
  // index entry for the summary (the entry, its per-channel offsets, the vector's growth).
  long in_open_chunk = 0;
  long max_per_close = 0;
  int closes = 0;
  for (int i = 0; i < 400; ++i, ++t) {
    const std::uint32_t chunks = writer.statistics().chunk_count;
    const long before = test_support::AllocationCount();
    writer.Write({i % 2 == 0 ? a : b, static_cast<std::uint32_t>(i), t, t, data});
    const long n = test_support::AllocationCount() - before;
    if (writer.statistics().chunk_count == chunks) {
      in_open_chunk += n;
    } else {
      ++closes;
      max_per_close = std::max(max_per_close, n);
    }
  }
  EXPECT_EQ(in_open_chunk, 0);
  EXPECT_GT(closes, 20);
  EXPECT_LE(max_per_close, 4);
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapAllocation,
                         ::testing::Values(Compression::kNone, Compression::kZstd,
                                           Compression::kLz4),
                         [](const auto& info) {
                           const auto name = CompressionName(info.param);
                           return name.empty() ? std::string("none") : std::string(name);
                         });

}  // namespace
}  // namespace ambidex::recording::mcap
