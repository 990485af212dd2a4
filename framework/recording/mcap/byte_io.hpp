#pragma once
/// @file
/// Little-endian encoding of MCAP's primitive fields (integers, length-prefixed strings and byte
/// arrays) into a growing buffer, and their checked decoding from a byte span. The reader never
/// reads past its span: a field that does not fit throws FormatError, which the MCAP reader turns
/// into "truncated" or into an error naming the byte offset.
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ambidex::recording::mcap {

/// A record or field that does not fit in the bytes that hold it.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Appends little-endian fields to `out` (which keeps its capacity between records).
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<std::uint8_t>& out) : out_(out) {}

  void U8(std::uint8_t v) { out_.push_back(v); }
  void U16(std::uint16_t v) { Int(v, 2); }
  void U32(std::uint32_t v) { Int(v, 4); }
  void U64(std::uint64_t v) { Int(v, 8); }
  /// A u32 length, then the bytes.
  void String(std::string_view s) {
    U32(static_cast<std::uint32_t>(s.size()));
    Raw({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()});
  }
  /// Bytes without a length prefix.
  void Raw(std::span<const std::uint8_t> bytes) {
    out_.insert(out_.end(), bytes.begin(), bytes.end());
  }
  /// Writes a placeholder u32 or u64 at the current end; Patch* fills it in later.
  std::size_t Placeholder(std::size_t bytes) {
    const std::size_t at = out_.size();
    out_.resize(out_.size() + bytes);
    return at;
  }
  void Patch32(std::size_t at, std::uint32_t v) { Store(at, v, 4); }
  void Patch64(std::size_t at, std::uint64_t v) { Store(at, v, 8); }
  std::size_t size() const { return out_.size(); }

 private:
  void Int(std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i)
      out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void Store(std::size_t at, std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i)
      out_[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
  }
  std::vector<std::uint8_t>& out_;
};

/// Reads little-endian fields from a span, front to back.
class ByteReader {
 public:
  explicit ByteReader(std::span<const std::uint8_t> data) : data_(data) {}

  std::uint8_t U8() { return static_cast<std::uint8_t>(Int(1)); }
  std::uint16_t U16() { return static_cast<std::uint16_t>(Int(2)); }
  std::uint32_t U32() { return static_cast<std::uint32_t>(Int(4)); }
  std::uint64_t U64() { return Int(8); }
  std::string String() {
    const auto bytes = Bytes(U32());
    return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
  }
  /// The next `n` bytes.
  std::span<const std::uint8_t> Bytes(std::uint64_t n) {
    Need(n);
    const auto out = data_.subspan(pos_, static_cast<std::size_t>(n));
    pos_ += static_cast<std::size_t>(n);
    return out;
  }
  std::span<const std::uint8_t> Rest() { return Bytes(remaining()); }
  std::size_t remaining() const { return data_.size() - pos_; }
  std::size_t position() const { return pos_; }

 private:
  void Need(std::uint64_t n) const {
    if (n > remaining())
      throw FormatError("a field of " + std::to_string(n) + " bytes with " +
                        std::to_string(remaining()) + " left");
  }
  std::uint64_t Int(int bytes) {
    Need(static_cast<std::uint64_t>(bytes));
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i)
      v |= static_cast<std::uint64_t>(data_[pos_ + static_cast<std::size_t>(i)]) << (8 * i);
    pos_ += static_cast<std::size_t>(bytes);
    return v;
  }
  std::span<const std::uint8_t> data_;
  std::size_t pos_ = 0;
};

}  // namespace ambidex::recording::mcap
