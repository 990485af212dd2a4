#pragma once
/// @file
/// Decoding and encoding of serialized messages by message codec: CDR (XCDR1 or XCDR2) with its
/// 4-byte encapsulation header, as DDS sends a sample and as MCAP's "cdr" message encoding stores
/// it. The transport's ReadCdr / WriteCdr (cdr_stream.hpp) for the codec's type: decoding checks
/// the bytes first, so that a corrupt or foreign recording is refused instead of being read out of
/// bounds.
#include <cstdint>
#include <span>
#include <vector>

#include "framework/msgs/codec.hpp"

namespace ambidex::msgs {

/// Fills a zeroed sample of the codec's type (AllocSample) from `cdr`.
/// @throws InputError saying what is wrong (too short, an unknown encapsulation, bytes that do
/// not hold a valid sample of the type).
void DecodeCdr(const MessageCodec& codec, std::span<const std::uint8_t> cdr, void* sample);
/// The same with a caller's buffer for the aligned copy of the bytes, so that decoding a stream
/// of samples into one reused sample does not allocate once the buffer has grown.
void DecodeCdr(const MessageCodec& codec, std::span<const std::uint8_t> cdr, void* sample,
               std::vector<std::uint64_t>& scratch);

/// The little-endian serialization of `sample` with its encapsulation header, in the XCDR version
/// Cyclone's writers use for the type (XCDR1 for @final types, XCDR2 otherwise).
std::vector<std::uint8_t> EncodeCdr(const MessageCodec& codec, const void* sample);

}  // namespace ambidex::msgs
