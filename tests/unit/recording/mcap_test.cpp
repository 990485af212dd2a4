// The MCAP writer and reader against each other and against the specification's layout: every
// message comes back in order with its fields, the summary counts what was written, the chunk
// and message indexes point at the records they name, a file cut at any byte scans up to its last
// complete chunk, and a corrupt chunk is an error naming the byte.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "framework/common/error.hpp"
#include "framework/recording/mcap/byte_io.hpp"
#include "framework/recording/mcap/reader.hpp"
#include "framework/recording/mcap/writer.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::recording::mcap {
namespace {

using test_support::TestTempDir;

struct Sent {
  std::uint16_t channel;
  std::uint32_t sequence;
  std::uint64_t log_time, publish_time;
  std::vector<std::uint8_t> data;
};

/// Messages of varying size on two channels, deterministic.
std::vector<Sent> MakeMessages(int n) {
  std::vector<Sent> out;
  for (int i = 0; i < n; ++i) {
    Sent s{static_cast<std::uint16_t>(i % 3 == 0 ? 1 : 0),
           static_cast<std::uint32_t>(i),
           1'000'000'000ull + 1000ull * static_cast<std::uint64_t>(i),
           999'000'000ull + 1000ull * static_cast<std::uint64_t>(i),
           {}};
    s.data.resize(static_cast<std::size_t>(8 + (i * 37) % 200));
    for (std::size_t k = 0; k < s.data.size(); ++k)
      s.data[k] = static_cast<std::uint8_t>((i * 31 + static_cast<int>(k)) & 0xff);
    out.push_back(std::move(s));
  }
  return out;
}

std::string WriteFile(const std::string& name, Compression compression,
                      const std::vector<Sent>& messages, std::size_t chunk_size = 2000) {
  const std::string path = (TestTempDir() / name).string();
  WriterOptions options;
  options.compression = compression;
  options.chunk_size = chunk_size;
  Writer writer(path, options);
  const std::string idl = "module m { struct A { long x; }; };";
  const auto schema = writer.AddSchema(
      "m::A", "omgidl", {reinterpret_cast<const std::uint8_t*>(idl.data()), idl.size()});
  EXPECT_EQ(writer.AddChannel(schema, "/a", "cdr", {{"reliability", "reliable"}}), 0);
  EXPECT_EQ(writer.AddChannel(schema, "/b", "cdr"), 1);
  for (const auto& m : messages)
    writer.Write({m.channel, m.sequence, m.log_time, m.publish_time, m.data});
  writer.Close();
  return path;
}

std::vector<std::uint8_t> Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<Sent> ScanAll(const Reader& reader, ScanResult* result = nullptr) {
  std::vector<Sent> got;
  Reader::Visitor v;
  v.message = [&](const MessageView& m) {
    got.push_back({m.channel_id, m.sequence, m.log_time, m.publish_time,
                   std::vector<std::uint8_t>(m.data.begin(), m.data.end())});
  };
  const ScanResult r = reader.Scan(v);
  if (result) *result = r;
  return got;
}

void ExpectSame(const std::vector<Sent>& a, const std::vector<Sent>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].channel, b[i].channel) << i;
    EXPECT_EQ(a[i].sequence, b[i].sequence) << i;
    EXPECT_EQ(a[i].log_time, b[i].log_time) << i;
    EXPECT_EQ(a[i].publish_time, b[i].publish_time) << i;
    EXPECT_EQ(a[i].data, b[i].data) << i;
  }
}

class McapRoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(McapRoundTrip, EveryMessageComesBackInOrderWithTheSummaryCountingThem) {
  const auto sent = MakeMessages(400);
  const std::string path =
      WriteFile(fmt::format("round_{}.mcap", CompressionName(GetParam())), GetParam(), sent);
  Reader reader(path);
  EXPECT_EQ(reader.library(), "ambidex");
  std::vector<Channel> channels;
  std::vector<Schema> schemas;
  Reader::Visitor v;
  std::vector<Sent> got;
  v.schema = [&](const Schema& s) { schemas.push_back(s); };
  v.channel = [&](const Channel& c) { channels.push_back(c); };
  v.message = [&](const MessageView& m) {
    got.push_back({m.channel_id, m.sequence, m.log_time, m.publish_time,
                   std::vector<std::uint8_t>(m.data.begin(), m.data.end())});
  };
  const ScanResult scan = reader.Scan(v);
  ExpectSame(got, sent);
  EXPECT_FALSE(scan.truncated);
  EXPECT_GT(scan.chunks, 10u);  // 2000-byte chunks
  ASSERT_EQ(schemas.size(), 1u);
  EXPECT_EQ(schemas[0].name, "m::A");
  ASSERT_EQ(channels.size(), 2u);
  EXPECT_EQ(channels[0].topic, "/a");
  EXPECT_EQ(channels[0].metadata.at("reliability"), "reliable");

  const auto summary = reader.ReadSummary();
  ASSERT_TRUE(summary.has_value());
  const auto& stats = summary->statistics;
  EXPECT_EQ(stats.message_count, sent.size());
  EXPECT_EQ(stats.chunk_count, scan.chunks);
  EXPECT_EQ(stats.channel_count, 2u);
  EXPECT_EQ(stats.schema_count, 1u);
  EXPECT_EQ(stats.message_start_time, sent.front().log_time);
  EXPECT_EQ(stats.message_end_time, sent.back().log_time);
  EXPECT_EQ(stats.channel_message_counts.at(1), 134u);  // i % 3 == 0 for i < 400
  EXPECT_EQ(stats.channel_message_counts.at(0), 266u);
  EXPECT_EQ(summary->chunk_indexes.size(), scan.chunks);
  EXPECT_EQ(summary->channels.size(), 2u);
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapRoundTrip,
                         ::testing::Values(Compression::kNone, Compression::kZstd,
                                           Compression::kLz4),
                         [](const auto& info) {
                           const auto name = CompressionName(info.param);
                           return name.empty() ? std::string("none") : std::string(name);
                         });

// The chunk index points at each chunk record, and each message index lists, for its channel,
// the log times and the offsets (in the chunk's uncompressed records) of exactly the chunk's
// messages: what a reader that seeks by time relies on.
TEST(Mcap, IndexesPointAtTheRecordsTheyName) {
  const auto sent = MakeMessages(120);
  const std::string path = WriteFile("index.mcap", Compression::kNone, sent, 1500);
  const auto bytes = Bytes(path);
  const auto summary = Reader(path).ReadSummary();
  ASSERT_TRUE(summary.has_value());
  std::size_t seen = 0;
  for (const auto& ci : summary->chunk_indexes) {
    ASSERT_LT(ci.chunk_start_offset + ci.chunk_length, bytes.size());
    EXPECT_EQ(bytes[ci.chunk_start_offset], static_cast<std::uint8_t>(Opcode::kChunk));
    // Uncompressed: the records are the chunk's last uncompressed_size bytes.
    const auto records = std::span<const std::uint8_t>(bytes).subspan(
        ci.chunk_start_offset + ci.chunk_length - ci.uncompressed_size, ci.uncompressed_size);
    for (const auto& [channel, offset] : ci.message_index_offsets) {
      EXPECT_EQ(bytes[offset], static_cast<std::uint8_t>(Opcode::kMessageIndex));
      ByteReader r(std::span<const std::uint8_t>(bytes).subspan(offset + 9));
      EXPECT_EQ(r.U16(), channel);
      const std::uint32_t n = r.U32() / 16;
      for (std::uint32_t k = 0; k < n; ++k) {
        const std::uint64_t time = r.U64();
        const std::uint64_t at = r.U64();
        ASSERT_LT(at, records.size());
        EXPECT_EQ(records[at], static_cast<std::uint8_t>(Opcode::kMessage));
        ByteReader m(records.subspan(at + 9));
        EXPECT_EQ(m.U16(), channel);
        const std::uint32_t sequence = m.U32();
        EXPECT_EQ(m.U64(), time);
        EXPECT_EQ(sent.at(sequence).log_time, time);
        EXPECT_GE(time, ci.message_start_time);
        EXPECT_LE(time, ci.message_end_time);
        ++seen;
      }
    }
  }
  EXPECT_EQ(seen, sent.size());
}

// A recorder killed mid-write leaves a prefix of the file. Every prefix scans without an error,
// says it is truncated, and yields a prefix of the messages that holds every complete chunk.
TEST(Mcap, AFileCutAnywhereScansUpToItsLastCompleteChunk) {
  const auto sent = MakeMessages(150);
  const std::string path = WriteFile("cut_source.mcap", Compression::kZstd, sent, 1500);
  const auto bytes = Bytes(path);
  const auto summary = Reader(path).ReadSummary();
  ASSERT_TRUE(summary.has_value());
  const std::string cut = (TestTempDir() / "cut.mcap").string();
  for (std::size_t size = 40; size < bytes.size(); size += 97) {
    std::ofstream(cut, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(size));
    Reader reader(cut);
    EXPECT_FALSE(reader.ReadSummary().has_value() && size < bytes.size() - 8) << size;
    ScanResult result;
    const auto got = ScanAll(reader, &result);
    // Messages of chunks that end within the prefix (chunks hold consecutive messages).
    std::uint64_t complete = 0;
    std::size_t expected = 0;
    for (const auto& ci : summary->chunk_indexes)
      if (ci.chunk_start_offset + ci.chunk_length <= size) {
        ++complete;
        for (const auto& m : sent)
          if (m.log_time >= ci.message_start_time && m.log_time <= ci.message_end_time) ++expected;
      }
    EXPECT_EQ(result.chunks, complete) << size;
    ASSERT_EQ(got.size(), expected) << size;
    ExpectSame(got, std::vector<Sent>(sent.begin(), sent.begin() + static_cast<long>(expected)));
    EXPECT_LE(result.valid_bytes, size);
    if (size < summary->chunk_indexes.back().chunk_start_offset) {
      EXPECT_TRUE(result.truncated);
    }
  }
}

TEST(Mcap, ACorruptChunkIsAnErrorNamingItsByte) {
  const auto sent = MakeMessages(40);
  const std::string path = WriteFile("corrupt_source.mcap", Compression::kNone, sent, 1500);
  auto bytes = Bytes(path);
  const auto summary = Reader(path).ReadSummary();
  ASSERT_TRUE(summary.has_value());
  const auto& ci = summary->chunk_indexes.at(1);
  bytes[ci.chunk_start_offset + ci.chunk_length - 3] ^= 0x5a;  // inside a message's data
  const std::string bad = (TestTempDir() / "corrupt.mcap").string();
  std::ofstream(bad, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  Reader reader(bad);
  try {
    ScanAll(reader);
    FAIL() << "a corrupt chunk scanned";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("CRC"), std::string::npos) << what;
    EXPECT_NE(what.find(fmt::format("byte {}", ci.chunk_start_offset)), std::string::npos) << what;
    EXPECT_NE(what.find(bad), std::string::npos) << what;
  }
}

TEST(Mcap, ANonMcapFileIsRefusedByName) {
  const std::string path = test_support::WriteTempFile("not.mcap", "hello, this is text\n");
  try {
    Reader reader(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not an MCAP file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Reader((TestTempDir() / "missing.mcap").string()), InputError);
}

TEST(Mcap, AnUnknownChannelIsRefused) {
  Writer writer((TestTempDir() / "unknown.mcap").string());
  const std::uint8_t byte = 1;
  EXPECT_THROW(writer.Write({3, 0, 0, 0, {&byte, 1}}), std::invalid_argument);
  EXPECT_THROW(writer.AddChannel(7, "/x", "cdr"), std::invalid_argument);
}

}  // namespace
}  // namespace ambidex::recording::mcap
