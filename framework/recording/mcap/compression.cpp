#include "framework/recording/mcap/compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <fmt/format.h>

#include <new>
#include <stdexcept>
#include <string>

#include "framework/recording/mcap/byte_io.hpp"

namespace ambidex::recording::mcap {

std::string_view CompressionName(Compression compression) {
  switch (compression) {
    case Compression::kZstd:
      return "zstd";
    case Compression::kLz4:
      return "lz4";
    case Compression::kNone:
      break;
  }
  return "";
}

bool ParseCompression(std::string_view name, Compression& out) {
  if (name.empty())
    out = Compression::kNone;
  else if (name == "zstd")
    out = Compression::kZstd;
  else if (name == "lz4")
    out = Compression::kLz4;
  else
    return false;
  return true;
}

namespace {
/// zstd's fastest standard level: a recorder runs beside a 1 kHz control loop.
constexpr int kZstdLevel = 1;
}  // namespace

struct Compressor::Contexts {
  ZSTD_CCtx* zstd = nullptr;
  LZ4F_cctx* lz4 = nullptr;
  ~Contexts() {
    ZSTD_freeCCtx(zstd);
    LZ4F_freeCompressionContext(lz4);
  }
};

Compressor::Compressor(Compression compression)
    : compression_(compression), contexts_(std::make_unique<Contexts>()) {
  if (compression_ == Compression::kZstd) {
    contexts_->zstd = ZSTD_createCCtx();
    if (contexts_->zstd == nullptr) throw std::runtime_error("zstd: cannot create a context");
  } else if (compression_ == Compression::kLz4) {
    if (LZ4F_isError(LZ4F_createCompressionContext(&contexts_->lz4, LZ4F_VERSION)))
      throw std::runtime_error("lz4: cannot create a context");
  }
}

Compressor::~Compressor() = default;

std::span<const std::uint8_t> Compressor::Compress(std::span<const std::uint8_t> in) {
  switch (compression_) {
    case Compression::kNone:
      return in;
    case Compression::kZstd: {
      out_.resize(ZSTD_compressBound(in.size()));
      const std::size_t n = ZSTD_compressCCtx(contexts_->zstd, out_.data(), out_.size(), in.data(),
                                              in.size(), kZstdLevel);
      if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
      return {out_.data(), n};
    }
    case Compression::kLz4: {
      LZ4F_preferences_t prefs = LZ4F_INIT_PREFERENCES;
      prefs.frameInfo.contentSize = in.size();
      out_.resize(LZ4F_HEADER_SIZE_MAX + LZ4F_compressBound(in.size(), &prefs));
      auto check = [](std::size_t r) {
        if (LZ4F_isError(r)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(r));
        return r;
      };
      std::size_t n = check(LZ4F_compressBegin(contexts_->lz4, out_.data(), out_.size(), &prefs));
      n += check(LZ4F_compressUpdate(contexts_->lz4, out_.data() + n, out_.size() - n, in.data(),
                                     in.size(), nullptr));
      n += check(LZ4F_compressEnd(contexts_->lz4, out_.data() + n, out_.size() - n, nullptr));
      return {out_.data(), n};
    }
  }
  return in;
}

namespace {
void DecompressLz4(std::span<const std::uint8_t> in, std::vector<std::uint8_t>& out) {
  LZ4F_dctx* dctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION)))
    throw FormatError("lz4: cannot create a context");
  struct Free {
    LZ4F_dctx* d;
    ~Free() { LZ4F_freeDecompressionContext(d); }
  } free_ctx{dctx};
  std::size_t in_pos = 0;
  std::size_t out_pos = 0;
  std::size_t hint = 1;
  while (in_pos < in.size() && hint != 0) {
    std::size_t src = in.size() - in_pos;
    std::size_t dst = out.size() - out_pos;
    hint = LZ4F_decompress(dctx, out.data() + out_pos, &dst, in.data() + in_pos, &src, nullptr);
    if (LZ4F_isError(hint)) throw FormatError(std::string("lz4: ") + LZ4F_getErrorName(hint));
    in_pos += src;
    out_pos += dst;
    if (src == 0 && dst == 0) break;  // output full but the frame goes on
  }
  if (hint != 0 || out_pos != out.size())
    throw FormatError("lz4: the frame does not hold the chunk's uncompressed size");
}
}  // namespace

void Decompress(Compression compression, std::span<const std::uint8_t> in,
                std::uint64_t uncompressed_size, std::vector<std::uint8_t>& out) {
  if (uncompressed_size > kMaxChunkBytes)
    throw FormatError(fmt::format("a chunk of {} bytes uncompressed (more than {})",
                                  uncompressed_size, kMaxChunkBytes));
  if (compression == Compression::kZstd) {
    // The frame says its size: a header that disagrees is refused before anything is allocated.
    const unsigned long long frame = ZSTD_getFrameContentSize(in.data(), in.size());
    if (frame == ZSTD_CONTENTSIZE_ERROR) throw FormatError("zstd: not a zstd frame");
    if (frame != ZSTD_CONTENTSIZE_UNKNOWN && frame != uncompressed_size)
      throw FormatError(fmt::format("zstd: the frame holds {} bytes, the chunk says {}", frame,
                                    uncompressed_size));
  }
  try {
    out.resize(static_cast<std::size_t>(uncompressed_size));
  } catch (const std::bad_alloc&) {
    throw FormatError(fmt::format("a chunk of {} bytes does not fit in memory", uncompressed_size));
  }
  switch (compression) {
    case Compression::kNone:
      if (in.size() != uncompressed_size)
        throw FormatError("an uncompressed chunk whose size is not its uncompressed size");
      std::copy(in.begin(), in.end(), out.begin());
      return;
    case Compression::kZstd: {
      const std::size_t n = ZSTD_decompress(out.data(), out.size(), in.data(), in.size());
      if (ZSTD_isError(n)) throw FormatError(std::string("zstd: ") + ZSTD_getErrorName(n));
      if (n != uncompressed_size)
        throw FormatError("zstd: the frame does not hold the chunk's uncompressed size");
      return;
    }
    case Compression::kLz4:
      DecompressLz4(in, out);
      return;
  }
}

}  // namespace ambidex::recording::mcap
