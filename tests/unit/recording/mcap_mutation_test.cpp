// Hostile files: seeded random mutations (bit flips, random bytes, cuts, inserted and removed
// ranges, corrupted length fields) of valid recordings and of valid CDR samples. The reader and the
// decoder give a result or an InputError, never a crash, a hang or another exception; CI runs this
// under AddressSanitizer and UBSan, where a read out of bounds ends the test.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "framework/common/error.hpp"
#include "framework/msgs/cdr.hpp"
#include "framework/msgs/codec.hpp"
#include "framework/msgs/messages.hpp"
#include "framework/recording/mcap/reader.hpp"
#include "framework/recording/mcap/writer.hpp"
#include "tests/support/temp_dir.hpp"

namespace ambidex::recording::mcap {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes ValidFile(Compression compression) {
  const std::string path = (test_support::TestTempDir() / "valid.mcap").string();
  {
    WriterOptions options;
    options.compression = compression;
    options.chunk_size = 700;
    Writer w(path, options);
    const std::string idl = "module m { struct A { long x; }; };";
    const auto s = w.AddSchema("m::A", "omgidl",
                               {reinterpret_cast<const std::uint8_t*>(idl.data()), idl.size()});
    const auto a = w.AddChannel(s, "/a", "cdr", {{"k", "v"}});
    const auto b = w.AddChannel(s, "/b", "cdr");
    Bytes data(40);
    for (int i = 0; i < 60; ++i) {
      for (std::size_t k = 0; k < data.size(); ++k)
        data[k] = static_cast<std::uint8_t>(i + k);
      w.Write({i % 2 ? a : b, static_cast<std::uint32_t>(i), 100u + static_cast<std::uint64_t>(i),
               100u + static_cast<std::uint64_t>(i), data});
    }
  }
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// One to four random mutations of `bytes`.
void Mutate(Bytes& bytes, std::mt19937_64& rng) {
  auto index = [&](std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng);
  };
  const int count = 1 + static_cast<int>(index(4));
  for (int m = 0; m < count && !bytes.empty(); ++m) {
    switch (index(6)) {
      case 0:
        bytes[index(bytes.size())] ^= static_cast<std::uint8_t>(1u << index(8));
        break;
      case 1:
        bytes[index(bytes.size())] = static_cast<std::uint8_t>(rng());
        break;
      case 2:
        bytes.resize(index(bytes.size()));
        break;
      case 3: {  // a length field: 8 bytes of garbage or of 0xff
        const std::size_t at = index(bytes.size());
        const bool ones = index(2) == 0;
        for (std::size_t k = at; k < std::min(bytes.size(), at + 8); ++k)
          bytes[k] = ones ? 0xff : static_cast<std::uint8_t>(rng());
        break;
      }
      case 4: {  // remove a range
        const std::size_t at = index(bytes.size());
        const std::size_t n = std::min(bytes.size() - at, index(64) + 1);
        bytes.erase(bytes.begin() + static_cast<long>(at),
                    bytes.begin() + static_cast<long>(at + n));
        break;
      }
      default: {  // repeat a range
        const std::size_t at = index(bytes.size());
        const std::size_t n = std::min(bytes.size() - at, index(64) + 1);
        const Bytes copy(bytes.begin() + static_cast<long>(at),
                         bytes.begin() + static_cast<long>(at + n));
        bytes.insert(bytes.begin() + static_cast<long>(index(bytes.size())), copy.begin(),
                     copy.end());
        break;
      }
    }
  }
}

class McapMutation : public ::testing::TestWithParam<Compression> {};

TEST_P(McapMutation, AMutatedFileReadsOrIsAnInputError) {
  const Bytes valid = ValidFile(GetParam());
  const std::string path = (test_support::TestTempDir() / "mutated.mcap").string();
  std::mt19937_64 rng(20261225 + static_cast<int>(GetParam()));
  int read = 0;
  int refused = 0;
  for (int i = 0; i < 1500; ++i) {
    Bytes bytes = valid;
    Mutate(bytes, rng);
    std::ofstream(path, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(bytes.data()),
               static_cast<std::streamsize>(bytes.size()));
    try {
      const Reader reader(path);
      (void)reader.ReadSummary();
      std::uint64_t payload = 0;
      Reader::Visitor v;
      v.message = [&](const MessageView& m) { payload += m.data.size(); };
      v.channel = [&](const Channel& c) { payload += c.topic.size() + c.metadata.size(); };
      reader.Scan(v);
      ++read;
    } catch (const InputError&) {
      ++refused;
    }
  }
  // Both outcomes occur: a cut reads up to its last complete chunk, a flipped bit in a chunk is
  // refused by its CRC.
  EXPECT_GT(read, 0);
  EXPECT_GT(refused, 0);
}

INSTANTIATE_TEST_SUITE_P(Compressions, McapMutation,
                         ::testing::Values(Compression::kNone, Compression::kZstd,
                                           Compression::kLz4),
                         [](const auto& info) {
                           const auto name = CompressionName(info.param);
                           return name.empty() ? std::string("none") : std::string(name);
                         });

TEST(CdrMutation, AMutatedSampleDecodesOrIsAnInputError) {
  const auto* codec = msgs::FindCodec("ambidex::msgs::Scene");
  ASSERT_NE(codec, nullptr);
  msgs::Sample<ambidex_msgs_Scene> scene;
  msgs::SetString(scene->header.frame_id, "world");
  auto obstacles = msgs::Resize(scene->obstacles, 3);
  for (auto& o : obstacles) {
    msgs::SetString(o.name, "box");
    msgs::Assign(o.shape.dimensions, std::vector<double>{0.1, 0.2, 0.3});
  }
  auto eefs = msgs::Resize(scene->grasps, 2);
  for (auto& e : eefs) {
    msgs::SetString(e.eef, "left");
    auto g = msgs::Resize(e.grasps, 2);
    msgs::SetString(g[0].name, "top");
    msgs::SetString(g[1].name, "side");
  }
  const Bytes valid = msgs::EncodeCdr(*codec, &scene.get());
  std::mt19937_64 rng(7);
  int decoded = 0;
  int refused = 0;
  for (int i = 0; i < 3000; ++i) {
    Bytes bytes = valid;
    Mutate(bytes, rng);
    void* sample = msgs::AllocSample(*codec);
    try {
      msgs::DecodeCdr(*codec, bytes, sample);
      EXPECT_FALSE(codec->ToJson(sample).empty());
      ++decoded;
    } catch (const InputError&) {
      ++refused;
    }
    msgs::FreeSample(*codec, sample);
  }
  EXPECT_GT(decoded, 0);
  EXPECT_GT(refused, 0);
}

}  // namespace
}  // namespace ambidex::recording::mcap
