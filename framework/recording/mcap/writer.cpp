#include "framework/recording/mcap/writer.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "framework/common/error.hpp"
#include "framework/recording/mcap/byte_io.hpp"

namespace ambidex::recording::mcap {
namespace {

std::uint32_t Crc(std::uint32_t crc, std::span<const std::uint8_t> bytes) {
  return static_cast<std::uint32_t>(crc32(crc, bytes.data(), static_cast<uInt>(bytes.size())));
}

/// Opens a record: the opcode and a placeholder for its length; EndRecord fills the length in.
std::size_t BeginRecord(ByteWriter& w, Opcode op) {
  w.U8(static_cast<std::uint8_t>(op));
  return w.Placeholder(8);
}
void EndRecord(ByteWriter& w, std::size_t length_at) {
  w.Patch64(length_at, w.size() - length_at - 8);
}

void WriteMap(ByteWriter& w, const std::map<std::string, std::string>& map) {
  const std::size_t at = w.Placeholder(4);
  for (const auto& [k, v] : map) {
    w.String(k);
    w.String(v);
  }
  w.Patch32(at, static_cast<std::uint32_t>(w.size() - at - 4));
}

template <class V>
void WriteIdMap(ByteWriter& w, const std::map<std::uint16_t, V>& map) {
  const std::size_t at = w.Placeholder(4);
  for (const auto& [k, v] : map) {
    w.U16(k);
    w.U64(v);
  }
  w.Patch32(at, static_cast<std::uint32_t>(w.size() - at - 4));
}

void WriteSchemaRecord(ByteWriter& w, const Schema& s) {
  const auto at = BeginRecord(w, Opcode::kSchema);
  w.U16(s.id);
  w.String(s.name);
  w.String(s.encoding);
  w.U32(static_cast<std::uint32_t>(s.data.size()));
  w.Raw(s.data);
  EndRecord(w, at);
}

void WriteChannelRecord(ByteWriter& w, const Channel& c) {
  const auto at = BeginRecord(w, Opcode::kChannel);
  w.U16(c.id);
  w.U16(c.schema_id);
  w.String(c.topic);
  w.String(c.message_encoding);
  WriteMap(w, c.metadata);
  EndRecord(w, at);
}

}  // namespace

Writer::Writer(const std::string& path, WriterOptions options)
    : path_(path), options_(std::move(options)), compressor_(options_.compression) {
  if (options_.chunk_size == 0) throw std::invalid_argument("mcap: chunk_size must be > 0");
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw Error(fmt::format("{}: cannot create: {}", path, std::strerror(errno)));
  chunk_.reserve(options_.chunk_size + options_.chunk_size / 4);
  std::vector<std::uint8_t> head(kMagic.begin(), kMagic.end());
  ByteWriter w(head);
  const auto at = BeginRecord(w, Opcode::kHeader);
  w.String(options_.profile);
  w.String(options_.library);
  EndRecord(w, at);
  Append(head);
}

Writer::~Writer() {
  try {
    Close();
  } catch (const std::exception& e) {
    spdlog::error("{}: closing the recording failed: {}", path_, e.what());
  }
}

void Writer::Append(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(fmt::format("{}: write failed: {}", path_, std::strerror(errno)));
    }
    done += static_cast<std::size_t>(n);
  }
  data_crc_ = Crc(data_crc_, bytes);
  offset_ += bytes.size();
}

std::uint16_t Writer::AddSchema(const std::string& name, const std::string& encoding,
                                std::span<const std::uint8_t> data) {
  Schema s;
  s.id = static_cast<std::uint16_t>(schemas_.size() + 1);
  s.name = name;
  s.encoding = encoding;
  s.data.assign(data.begin(), data.end());
  ByteWriter w(chunk_);
  WriteSchemaRecord(w, s);
  schemas_.push_back(std::move(s));
  statistics_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  return schemas_.back().id;
}

std::uint16_t Writer::AddChannel(std::uint16_t schema_id, const std::string& topic,
                                 const std::string& message_encoding,
                                 const std::map<std::string, std::string>& metadata) {
  if (schema_id > schemas_.size())
    throw std::invalid_argument(fmt::format("mcap: unknown schema id {}", schema_id));
  Channel c{static_cast<std::uint16_t>(channels_.size()), schema_id, topic, message_encoding,
            metadata};
  ByteWriter w(chunk_);
  WriteChannelRecord(w, c);
  channels_.push_back(std::move(c));
  chunk_index_.emplace_back();
  statistics_.channel_count = static_cast<std::uint32_t>(channels_.size());
  return channels_.back().id;
}

void Writer::Write(const MessageView& m) {
  if (m.channel_id >= channels_.size())
    throw std::invalid_argument(fmt::format("mcap: unknown channel id {}", m.channel_id));
  if (fd_ < 0) throw Error(fmt::format("{}: write after Close()", path_));
  chunk_index_[m.channel_id].emplace_back(m.log_time, chunk_.size());
  ByteWriter w(chunk_);
  const auto at = BeginRecord(w, Opcode::kMessage);
  w.U16(m.channel_id);
  w.U32(m.sequence);
  w.U64(m.log_time);
  w.U64(m.publish_time);
  w.Raw(m.data);
  EndRecord(w, at);

  if (!chunk_has_messages_ || m.log_time < chunk_start_time_) chunk_start_time_ = m.log_time;
  if (!chunk_has_messages_ || m.log_time > chunk_end_time_) chunk_end_time_ = m.log_time;
  chunk_has_messages_ = true;
  auto& stats = statistics_;
  if (stats.message_count == 0 || m.log_time < stats.message_start_time)
    stats.message_start_time = m.log_time;
  if (stats.message_count == 0 || m.log_time > stats.message_end_time)
    stats.message_end_time = m.log_time;
  ++stats.message_count;
  ++stats.channel_message_counts[m.channel_id];
  if (chunk_.size() >= options_.chunk_size) FlushChunk();
}

void Writer::FlushChunk() {
  if (chunk_.empty() || fd_ < 0) return;
  WriteChunkRecords();
  chunk_.clear();
  for (auto& index : chunk_index_)
    index.clear();
  chunk_has_messages_ = false;
  chunk_start_time_ = chunk_end_time_ = 0;
}

void Writer::WriteChunkRecords() {
  const std::span<const std::uint8_t> records(chunk_);
  const std::span<const std::uint8_t> packed = compressor_.Compress(records);
  const std::string_view compression = CompressionName(options_.compression);

  ChunkIndex index;
  index.message_start_time = chunk_start_time_;
  index.message_end_time = chunk_end_time_;
  index.chunk_start_offset = offset_;
  index.compression = options_.compression;
  index.compressed_size = packed.size();
  index.uncompressed_size = records.size();

  scratch_.clear();
  ByteWriter w(scratch_);
  const auto at = BeginRecord(w, Opcode::kChunk);
  w.U64(chunk_start_time_);
  w.U64(chunk_end_time_);
  w.U64(records.size());
  w.U32(Crc(0, records));
  w.String(compression);
  w.U64(packed.size());
  w.Patch64(at, (w.size() - at - 8) + packed.size());
  index.chunk_length = w.size() + packed.size();
  Append(scratch_);
  Append(packed);

  scratch_.clear();
  const std::uint64_t index_start = offset_;
  for (std::size_t ch = 0; ch < chunk_index_.size(); ++ch) {
    if (chunk_index_[ch].empty()) continue;
    index.message_index_offsets[static_cast<std::uint16_t>(ch)] = index_start + scratch_.size();
    const auto rec = BeginRecord(w, Opcode::kMessageIndex);
    w.U16(static_cast<std::uint16_t>(ch));
    w.U32(static_cast<std::uint32_t>(chunk_index_[ch].size() * 16));
    for (const auto& [time, offset] : chunk_index_[ch]) {
      w.U64(time);
      w.U64(offset);
    }
    EndRecord(w, rec);
  }
  index.message_index_length = scratch_.size();
  Append(scratch_);
  chunk_indexes_.push_back(std::move(index));
  ++statistics_.chunk_count;
}

void Writer::Close() {
  if (fd_ < 0) return;
  FlushChunk();
  WriteSummary();
  ::close(fd_);
  fd_ = -1;
}

void Writer::WriteSummary() {
  std::vector<std::uint8_t> out;
  ByteWriter w(out);
  auto rec = BeginRecord(w, Opcode::kDataEnd);
  w.U32(data_crc_);
  EndRecord(w, rec);
  Append(out);
  out.clear();

  const std::uint64_t summary_start = offset_;
  struct Group {
    Opcode op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](Opcode op, auto&& write_records) {
    const std::size_t begin = out.size();
    write_records();
    if (out.size() > begin) groups.push_back({op, summary_start + begin, out.size() - begin});
  };
  group(Opcode::kSchema, [&] {
    for (const auto& s : schemas_)
      WriteSchemaRecord(w, s);
  });
  group(Opcode::kChannel, [&] {
    for (const auto& c : channels_)
      WriteChannelRecord(w, c);
  });
  group(Opcode::kStatistics, [&] {
    const auto& s = statistics_;
    const auto at = BeginRecord(w, Opcode::kStatistics);
    w.U64(s.message_count);
    w.U16(s.schema_count);
    w.U32(s.channel_count);
    w.U32(s.attachment_count);
    w.U32(s.metadata_count);
    w.U32(s.chunk_count);
    w.U64(s.message_start_time);
    w.U64(s.message_end_time);
    WriteIdMap(w, s.channel_message_counts);
    EndRecord(w, at);
  });
  group(Opcode::kChunkIndex, [&] {
    for (const auto& c : chunk_indexes_) {
      const auto at = BeginRecord(w, Opcode::kChunkIndex);
      w.U64(c.message_start_time);
      w.U64(c.message_end_time);
      w.U64(c.chunk_start_offset);
      w.U64(c.chunk_length);
      WriteIdMap(w, c.message_index_offsets);
      w.U64(c.message_index_length);
      w.String(CompressionName(c.compression));
      w.U64(c.compressed_size);
      w.U64(c.uncompressed_size);
      EndRecord(w, at);
    }
  });
  const std::uint64_t summary_offset_start = summary_start + out.size();
  for (const auto& g : groups) {
    const auto at = BeginRecord(w, Opcode::kSummaryOffset);
    w.U8(static_cast<std::uint8_t>(g.op));
    w.U64(g.start);
    w.U64(g.length);
    EndRecord(w, at);
  }
  w.U8(static_cast<std::uint8_t>(Opcode::kFooter));
  w.U64(20);  // the length first: the CRC below covers it
  w.U64(summary_start);
  w.U64(summary_offset_start);
  // The summary CRC covers the summary and summary offset sections and the footer up to here.
  w.U32(Crc(0, out));
  w.Raw(kMagic);
  Append(out);
}

}  // namespace ambidex::recording::mcap
