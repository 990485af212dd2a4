#pragma once
/// @file
/// Reading and writing samples in their serialized form: CDR (XCDR1 or XCDR2) with its 4-byte
/// encapsulation header, as DDS sends a sample and as a recording stores it. Reading checks the
/// bytes against the type first (Cyclone's own validation, then cdr_completeness.hpp), so that a
/// corrupt sample, from a file or from another participant, is refused instead of being read out
/// of bounds or aborting the process.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

struct dds_topic_descriptor;

namespace ambidex::transport {

/// Fills a sample of the descriptor's type (zeroed, or filled by an earlier read: its strings and
/// sequences are reused) from `cdr`. `scratch` holds the aligned copy of the bytes; once it has
/// grown, reading allocates only what the sample's strings and sequences need.
/// @throws InputError naming `type_name` and what is wrong: too short, an unknown encapsulation,
///   bytes that do not hold a valid sample of the type, or a sample Cyclone cannot read.
void ReadCdr(const dds_topic_descriptor& descriptor, std::string_view type_name,
             std::span<const std::uint8_t> cdr, void* sample, std::vector<std::uint64_t>& scratch);

/// The little-endian serialization of `sample` with its encapsulation header, in the XCDR version
/// Cyclone's writers use for the type (XCDR1 for @final types, XCDR2 otherwise).
std::vector<std::uint8_t> WriteCdr(const dds_topic_descriptor& descriptor, const void* sample);

/// Whether Cyclone's own reader can abort on a sample of this type that passes its validation
/// (cdr_completeness.hpp), so that a reader must check each sample (ReadCdr) before reading it.
bool NeedsCheckedReads(const dds_topic_descriptor& descriptor);

}  // namespace ambidex::transport
