#pragma once
/// @file
/// The MCAP records this project writes and reads (https://mcap.dev/spec, format version 0): their
/// opcodes and the fields a reader of ours needs. A file is the magic, a Header, a data section
/// of Chunks (each followed by one MessageIndex per channel it holds), DataEnd, a summary section
/// (Schemas, Channels, Statistics, ChunkIndexes), SummaryOffsets, the Footer and the magic again.
#include <array>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ambidex::recording::mcap {

/// "\x89MCAP0\r\n": the first and the last 8 bytes of every MCAP file.
inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// How a chunk's records are compressed: MCAP's names "", "zstd" and "lz4" (the LZ4 frame format).
enum class Compression { kNone, kZstd, kLz4 };
std::string_view CompressionName(Compression compression);
/// The compression named `name`; false for a name MCAP does not define.
bool ParseCompression(std::string_view name, Compression& out);

struct Schema {
  std::uint16_t id = 0;            ///< >= 1 (0 means "no schema" on a channel)
  std::string name;                ///< "ambidex::msgs::JointState"
  std::string encoding;            ///< "omgidl"
  std::vector<std::uint8_t> data;  ///< the IDL text
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  ///< "cdr"
  std::map<std::string, std::string> metadata;
};

/// A message as the reader hands it out; `data` is valid only during the visit.
struct MessageView {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;      ///< ns since the Unix epoch (when the recorder received it)
  std::uint64_t publish_time = 0;  ///< ns since the Unix epoch (the writer's source timestamp)
  std::span<const std::uint8_t> data;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct ChunkIndex {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;  ///< file offset of the chunk's opcode
  std::uint64_t chunk_length = 0;        ///< bytes of the whole chunk record
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;  ///< channel -> file offset
  std::uint64_t message_index_length = 0;  ///< bytes of the message index records after the chunk
  Compression compression = Compression::kNone;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

}  // namespace ambidex::recording::mcap
