#pragma once
/// @file
/// Writes an MCAP file (https://mcap.dev/spec): messages go into chunks of about `chunk_size`
/// uncompressed bytes, each chunk followed by a message index per channel so that a reader can
/// seek by time; Close() adds the summary (schemas, channels, statistics, chunk indexes) and the
/// footer. A chunk reaches the file when it closes, so a process killed mid-recording loses only
/// the open chunk: the file stays readable by a scan up to the last complete chunk.
///
/// Schemas and channels are also written into the open chunk when added, so that a reader that
/// scans the data section meets them before their first message. Write() copies into buffers that
/// keep their capacity, so the steady state does not allocate. Not thread-safe.
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "framework/recording/mcap/compression.hpp"
#include "framework/recording/mcap/records.hpp"

namespace ambidex::recording::mcap {

struct WriterOptions {
  Compression compression = Compression::kZstd;
  /// A chunk closes once its uncompressed records reach this many bytes (> 0).
  std::size_t chunk_size = 1 << 20;
  std::string profile;  ///< the Header's profile ("" for none, as for CDR over DDS)
  std::string library = "ambidex";
};

class Writer {
 public:
  /// Creates (or truncates) `path` and writes the magic and the Header.
  /// @throws Error naming the path when it cannot be created.
  Writer(const std::string& path, WriterOptions options = {});
  /// Closes the file as Close() does; an error is logged, not thrown.
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Adds a schema; returns its id (1, 2, ...).
  std::uint16_t AddSchema(const std::string& name, const std::string& encoding,
                          std::span<const std::uint8_t> data);
  /// Adds a channel on a schema returned by AddSchema (or 0 for none); returns its id (0, 1, ...).
  /// @throws std::invalid_argument for an unknown schema id.
  std::uint16_t AddChannel(std::uint16_t schema_id, const std::string& topic,
                           const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata = {});

  /// Appends a message to the open chunk; closes the chunk when it is full.
  /// @throws std::invalid_argument for an unknown channel; Error when the file cannot be written.
  void Write(const MessageView& message);

  /// Writes the open chunk (if it holds anything) to the file now.
  void FlushChunk();
  /// Flushes, writes DataEnd, the summary and the footer, and closes the file. Idempotent.
  void Close();

  const Statistics& statistics() const { return statistics_; }
  /// Bytes written to the file so far.
  std::uint64_t bytes_written() const { return offset_; }

 private:
  void Append(std::span<const std::uint8_t> bytes);
  void WriteChunkRecords();
  void WriteSummary();

  std::string path_;
  WriterOptions options_;
  int fd_ = -1;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;

  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  Statistics statistics_;
  std::vector<ChunkIndex> chunk_indexes_;

  // The open chunk: its records, time range, and (timestamp, offset) pairs per channel.
  std::vector<std::uint8_t> chunk_;
  std::uint64_t chunk_start_time_ = 0;
  std::uint64_t chunk_end_time_ = 0;
  bool chunk_has_messages_ = false;
  std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<std::uint8_t> scratch_;  ///< the chunk header and message index records
  Compressor compressor_;
};

}  // namespace ambidex::recording::mcap
