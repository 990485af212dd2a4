#pragma once
/// @file
/// Chunk compression with Debian's libraries: zstd (libzstd) and the LZ4 frame format (liblz4),
/// the two MCAP names. A Compressor keeps its library contexts and output buffer between chunks,
/// so that a recorder's steady state does not allocate.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "framework/recording/mcap/records.hpp"

namespace ambidex::recording::mcap {

class Compressor {
 public:
  explicit Compressor(Compression compression);
  ~Compressor();
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;

  /// Compresses `in`; the result is valid until the next call. kNone returns `in` itself.
  /// @throws std::runtime_error with the library's message.
  std::span<const std::uint8_t> Compress(std::span<const std::uint8_t> in);
  Compression compression() const { return compression_; }

 private:
  struct Contexts;
  Compression compression_;
  std::unique_ptr<Contexts> contexts_;
  std::vector<std::uint8_t> out_;
};

/// The largest chunk a reader decompresses (1 GiB): a writer of ours closes its chunks at
/// WriterOptions::chunk_size (1 MiB by default), and a corrupt header must not allocate the
/// machine.
inline constexpr std::uint64_t kMaxChunkBytes = std::uint64_t{1} << 30;

/// Decompresses a chunk's records into `out` (resized to `uncompressed_size`).
/// @throws FormatError when the data is corrupt, does not have `uncompressed_size` bytes, or is
/// larger than kMaxChunkBytes.
void Decompress(Compression compression, std::span<const std::uint8_t> in,
                std::uint64_t uncompressed_size, std::vector<std::uint8_t>& out);

}  // namespace ambidex::recording::mcap
