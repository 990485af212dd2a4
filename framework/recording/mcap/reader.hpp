#pragma once
/// @file
/// Reads an MCAP file of ours or of any other writer that follows https://mcap.dev/spec. Scan()
/// walks the data section in file order, decompresses each chunk and checks its CRC, and hands
/// out schemas, channels and messages as it meets them. A file cut short (a recorder killed
/// mid-chunk) scans up to its last complete record and reports `truncated`; a corrupt record
/// (bad CRC, impossible length) is an InputError naming the file and the byte offset.
/// ReadSummary() reads the summary section through the footer without touching the data.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "framework/recording/mcap/records.hpp"

namespace ambidex::recording::mcap {

/// What the summary section says (absent from a file whose recorder did not close it).
struct Summary {
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  Statistics statistics;
  std::vector<ChunkIndex> chunk_indexes;
};

/// What a scan met, beyond the messages it handed out.
struct ScanResult {
  std::uint64_t messages = 0;
  std::uint64_t chunks = 0;
  bool truncated = false;         ///< the data section ends without DataEnd (a crash)
  std::uint64_t valid_bytes = 0;  ///< bytes up to the end of the last complete record
};

class Reader {
 public:
  /// Reads `path` into memory and checks the leading magic and the Header.
  /// @throws InputError naming the path when it cannot be read or is not an MCAP file.
  explicit Reader(const std::string& path);

  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  std::uint64_t file_size() const { return bytes_.size(); }

  /// The summary, when the file ends with a valid footer and magic and its summary CRC matches;
  /// std::nullopt when there is none (a recording cut short).
  /// @throws InputError when the footer is there but the summary is corrupt.
  std::optional<Summary> ReadSummary() const;

  struct Visitor {
    std::function<void(const Schema&)> schema;
    std::function<void(const Channel&)> channel;
    /// Called for each message in file order; the data is valid during the call only.
    std::function<void(const MessageView&)> message;
  };
  /// Scans the data section (see the file comment). Every callback may be empty.
  /// @throws InputError (path and offset) on a corrupt record; whatever a callback throws.
  ScanResult Scan(const Visitor& visitor) const;

 private:
  void ScanRecords(std::span<const std::uint8_t> records, std::uint64_t base, bool in_chunk,
                   const Visitor& visitor, ScanResult& result, bool& data_end) const;
  std::string path_;
  std::vector<std::uint8_t> bytes_;
  std::string profile_;
  std::string library_;
  std::size_t data_start_ = 0;  ///< the first record after the Header
};

}  // namespace ambidex::recording::mcap
