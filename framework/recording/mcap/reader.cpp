#include "framework/recording/mcap/reader.hpp"

#include <zlib.h>

#include <algorithm>
#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/recording/mcap/byte_io.hpp"
#include "framework/recording/mcap/compression.hpp"

namespace ambidex::recording::mcap {
namespace {

constexpr std::size_t kRecordHead = 9;  ///< opcode + u64 length
constexpr std::size_t kFooterRecord = kRecordHead + 20;

std::uint32_t Crc(std::span<const std::uint8_t> bytes) {
  return static_cast<std::uint32_t>(crc32(0, bytes.data(), static_cast<uInt>(bytes.size())));
}

std::map<std::string, std::string> ReadMap(ByteReader& r) {
  ByteReader m(r.Bytes(r.U32()));
  std::map<std::string, std::string> out;
  while (m.remaining() > 0) {
    std::string k = m.String();
    out[std::move(k)] = m.String();
  }
  return out;
}

std::map<std::uint16_t, std::uint64_t> ReadIdMap(ByteReader& r) {
  ByteReader m(r.Bytes(r.U32()));
  std::map<std::uint16_t, std::uint64_t> out;
  while (m.remaining() > 0) {
    const std::uint16_t k = m.U16();
    out[k] = m.U64();
  }
  return out;
}

Schema ReadSchema(ByteReader r) {
  Schema s;
  s.id = r.U16();
  s.name = r.String();
  s.encoding = r.String();
  const auto data = r.Bytes(r.U32());
  s.data.assign(data.begin(), data.end());
  return s;
}

Channel ReadChannel(ByteReader r) {
  Channel c;
  c.id = r.U16();
  c.schema_id = r.U16();
  c.topic = r.String();
  c.message_encoding = r.String();
  c.metadata = ReadMap(r);
  return c;
}

MessageView ReadMessage(ByteReader r) {
  MessageView m;
  m.channel_id = r.U16();
  m.sequence = r.U32();
  m.log_time = r.U64();
  m.publish_time = r.U64();
  m.data = r.Rest();
  return m;
}

Statistics ReadStatistics(ByteReader r) {
  Statistics s;
  s.message_count = r.U64();
  s.schema_count = r.U16();
  s.channel_count = r.U32();
  s.attachment_count = r.U32();
  s.metadata_count = r.U32();
  s.chunk_count = r.U32();
  s.message_start_time = r.U64();
  s.message_end_time = r.U64();
  s.channel_message_counts = ReadIdMap(r);
  return s;
}

ChunkIndex ReadChunkIndex(ByteReader r) {
  ChunkIndex c;
  c.message_start_time = r.U64();
  c.message_end_time = r.U64();
  c.chunk_start_offset = r.U64();
  c.chunk_length = r.U64();
  c.message_index_offsets = ReadIdMap(r);
  c.message_index_length = r.U64();
  const std::string compression = r.String();
  if (!ParseCompression(compression, c.compression))
    throw FormatError(fmt::format("unknown compression '{}'", compression));
  c.compressed_size = r.U64();
  c.uncompressed_size = r.U64();
  return c;
}

}  // namespace

Reader::Reader(const std::string& path) : path_(path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open", path));
  bytes_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (bytes_.size() < kMagic.size() || !std::equal(kMagic.begin(), kMagic.end(), bytes_.begin()))
    throw InputError(fmt::format("{}: not an MCAP file (no MCAP magic at byte 0)", path));
  try {
    ByteReader r(std::span<const std::uint8_t>(bytes_).subspan(kMagic.size()));
    if (static_cast<Opcode>(r.U8()) != Opcode::kHeader)
      throw FormatError("the first record is not a Header");
    ByteReader header(r.Bytes(r.U64()));
    profile_ = header.String();
    library_ = header.String();
    data_start_ = kMagic.size() + r.position();
  } catch (const FormatError& e) {
    throw InputError(fmt::format("{}: bad MCAP header at byte 8: {}", path, e.what()));
  }
}

std::optional<Summary> Reader::ReadSummary() const {
  const std::size_t n = bytes_.size();
  if (n < data_start_ + kFooterRecord + kMagic.size() ||
      !std::equal(kMagic.begin(), kMagic.end(), bytes_.end() - kMagic.size()))
    return std::nullopt;
  const std::size_t footer_at = n - kMagic.size() - kFooterRecord;
  ByteReader footer(std::span<const std::uint8_t>(bytes_).subspan(footer_at, kFooterRecord));
  if (static_cast<Opcode>(footer.U8()) != Opcode::kFooter || footer.U64() != 20)
    return std::nullopt;
  const std::uint64_t summary_start = footer.U64();
  const std::uint64_t summary_offset_start = footer.U64();
  const std::uint32_t summary_crc = footer.U32();
  Summary summary;
  if (summary_start == 0) return summary;
  if (summary_start < data_start_ || summary_start > footer_at ||
      (summary_offset_start != 0 &&
       (summary_offset_start < summary_start || summary_offset_start > footer_at)))
    throw InputError(
        fmt::format("{}: the footer at byte {} points outside the file", path_, footer_at));
  if (summary_crc != 0) {
    const auto covered = std::span<const std::uint8_t>(bytes_).subspan(
        summary_start, footer_at + kRecordHead + 16 - summary_start);
    if (Crc(covered) != summary_crc)
      throw InputError(
          fmt::format("{}: summary CRC mismatch (summary at byte {})", path_, summary_start));
  }
  const std::size_t end = summary_offset_start != 0 ? summary_offset_start : footer_at;
  ByteReader r(std::span<const std::uint8_t>(bytes_).subspan(summary_start, end - summary_start));
  try {
    while (r.remaining() > 0) {
      const auto op = static_cast<Opcode>(r.U8());
      ByteReader body(r.Bytes(r.U64()));
      switch (op) {
        case Opcode::kSchema:
          summary.schemas.push_back(ReadSchema(body));
          break;
        case Opcode::kChannel:
          summary.channels.push_back(ReadChannel(body));
          break;
        case Opcode::kStatistics:
          summary.statistics = ReadStatistics(body);
          break;
        case Opcode::kChunkIndex:
          summary.chunk_indexes.push_back(ReadChunkIndex(body));
          break;
        default:
          break;  // attachment and metadata indexes: not used here
      }
    }
  } catch (const FormatError& e) {
    throw InputError(fmt::format("{}: corrupt summary record near byte {}: {}", path_,
                                 summary_start + r.position(), e.what()));
  }
  return summary;
}

ScanResult Reader::Scan(const Visitor& visitor) const {
  ScanResult result;
  bool data_end = false;
  const auto data = std::span<const std::uint8_t>(bytes_).subspan(data_start_);
  ScanRecords(data, data_start_, false, visitor, result, data_end);
  result.truncated = !data_end;
  return result;
}

void Reader::ScanRecords(std::span<const std::uint8_t> records, std::uint64_t base, bool in_chunk,
                         const Visitor& visitor, ScanResult& result, bool& data_end) const {
  ByteReader r(records);
  std::vector<std::uint8_t> chunk;
  while (r.remaining() > 0 && !data_end) {
    const std::uint64_t at = base + r.position();
    if (r.remaining() < kRecordHead) {
      if (in_chunk)
        throw InputError(fmt::format("{}: a record cut short at byte {} of a chunk", path_, at));
      return;  // truncated file
    }
    const auto op = static_cast<Opcode>(r.U8());
    const std::uint64_t length = r.U64();
    if (length > r.remaining()) {
      if (in_chunk)
        throw InputError(
            fmt::format("{}: record at byte {} of a chunk is longer than the chunk", path_, at));
      return;  // the recorder died while writing this record
    }
    ByteReader body(r.Bytes(length));
    try {
      switch (op) {
        case Opcode::kSchema:
          if (visitor.schema) visitor.schema(ReadSchema(body));
          break;
        case Opcode::kChannel:
          if (visitor.channel) visitor.channel(ReadChannel(body));
          break;
        case Opcode::kMessage:
          ++result.messages;
          if (visitor.message) visitor.message(ReadMessage(body));
          break;
        case Opcode::kChunk: {
          if (in_chunk) throw FormatError("a chunk inside a chunk");
          body.U64();  // start and end time: the messages carry their own
          body.U64();
          const std::uint64_t uncompressed_size = body.U64();
          const std::uint32_t crc = body.U32();
          Compression compression;
          const std::string name = body.String();
          if (!ParseCompression(name, compression))
            throw FormatError(fmt::format("unknown compression '{}'", name));
          const auto packed = body.Bytes(body.U64());
          Decompress(compression, packed, uncompressed_size, chunk);
          if (crc != 0 && Crc(chunk) != crc) throw FormatError("chunk CRC mismatch");
          ScanRecords(chunk, 0, true, visitor, result, data_end);
          ++result.chunks;
          break;
        }
        case Opcode::kDataEnd:
          if (!in_chunk) data_end = true;
          break;
        default:
          break;  // message indexes, attachments, metadata: not needed by a scan
      }
    } catch (const FormatError& e) {
      throw InputError(fmt::format("{}: corrupt record (opcode 0x{:02x}) at byte {}{}: {}", path_,
                                   static_cast<int>(op), at, in_chunk ? " of a chunk" : "",
                                   e.what()));
    }
    if (!in_chunk) result.valid_bytes = base + r.position();
  }
}

}  // namespace ambidex::recording::mcap
