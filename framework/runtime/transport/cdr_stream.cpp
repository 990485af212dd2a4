#include "framework/runtime/transport/cdr_stream.hpp"

#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>

#include <cstring>

#include <fmt/format.h>

#include "framework/common/error.hpp"
#include "framework/runtime/transport/cdr_completeness.hpp"

namespace ambidex::transport {
namespace {

constexpr std::size_t kHeaderBytes = 4;

/// The XCDR version of an encapsulation identifier (RTPS 9.4.2.12 / XTypes 7.6.3.1.2), or 0.
std::uint32_t XcdrVersion(std::uint16_t id) {
  if (id <= 0x0003) return 1;                  // CDR_BE, CDR_LE, PL_CDR_BE, PL_CDR_LE
  if (id >= 0x0006 && id <= 0x000b) return 2;  // CDR2, D_CDR2, PL_CDR2 (BE, LE)
  return 0;
}

/// Whether the top-level type is @final (its first op is not a delimited / parameter header).
bool IsFinal(const dds_topic_descriptor& d) {
  const std::uint32_t op = d.m_ops[0];
  return DDS_OP(op) != DDS_OP_DLC && DDS_OP(op) != DDS_OP_PLC;
}

}  // namespace

void ReadCdr(const dds_topic_descriptor& descriptor, std::string_view type_name,
             std::span<const std::uint8_t> cdr, void* sample, std::vector<std::uint64_t>& scratch) {
  if (cdr.size() < kHeaderBytes)
    throw InputError(fmt::format("{}: {} bytes, shorter than a CDR header", type_name, cdr.size()));
  const std::uint16_t id = static_cast<std::uint16_t>((cdr[0] << 8) | cdr[1]);
  const std::uint32_t xcdr = XcdrVersion(id);
  if (xcdr == 0)
    throw InputError(fmt::format("{}: unknown CDR encapsulation 0x{:04x}", type_name, id));
  const bool big_endian = (id & 1) == 0;
  // XCDR2 pads the payload to a multiple of 4 and says how much in the options' low 2 bits.
  const std::size_t padding = xcdr == 2 ? (cdr[3] & 0x3) : 0;
  if (cdr.size() < kHeaderBytes + padding)
    throw InputError(fmt::format("{}: CDR padding beyond the data", type_name));
  const auto size = static_cast<std::uint32_t>(cdr.size() - kHeaderBytes - padding);
  // An aligned, writable copy: validation byte-swaps in place, and reads are aligned.
  const std::size_t words = (size + 7) / 8 + 1;
  if (scratch.size() < words) scratch.resize(words);
  auto* data = reinterpret_cast<char*>(scratch.data());
  std::memcpy(data, cdr.data() + kHeaderBytes, size);
  std::uint32_t offset = 0;
  if (dds_stream_normalize_data(data, &offset, size, big_endian, xcdr, descriptor.m_ops) == nullptr)
    throw InputError(fmt::format("{}: {} bytes that do not hold a valid sample of the type",
                                 type_name, cdr.size()));
  if (xcdr == 2 && !internal::CycloneCanRead(data, size, descriptor.m_ops))
    throw InputError(
        fmt::format("{}: a struct of the sample lacks members this build cannot "
                    "fill in (a corrupt sample, or one of an older type)",
                    type_name));
  dds_istream_t is;
  dds_istream_init(&is, size, data, xcdr);
  dds_stream_read(&is, static_cast<char*>(sample), descriptor.m_ops);
  dds_istream_fini(&is);
}

std::vector<std::uint8_t> WriteCdr(const dds_topic_descriptor& descriptor, const void* sample) {
  const std::uint32_t xcdr = IsFinal(descriptor) ? 1 : 2;
  dds_ostreamLE_t os;
  dds_ostreamLE_init(&os, 0, xcdr);
  dds_stream_writeLE(&os, static_cast<const char*>(sample), descriptor.m_ops);
  const std::uint32_t size = os.x.m_index;
  const std::uint32_t padding = xcdr == 2 ? (4 - size % 4) % 4 : 0;
  std::vector<std::uint8_t> out(kHeaderBytes + size + padding, 0);
  const std::uint16_t id = xcdr == 1 ? 0x0001 : (IsFinal(descriptor) ? 0x0007 : 0x0009);
  out[0] = static_cast<std::uint8_t>(id >> 8);
  out[1] = static_cast<std::uint8_t>(id & 0xff);
  out[3] = static_cast<std::uint8_t>(padding);
  if (size > 0) std::memcpy(out.data() + kHeaderBytes, os.x.m_buffer, size);
  dds_ostreamLE_fini(&os);
  return out;
}

bool NeedsCheckedReads(const dds_topic_descriptor& descriptor) {
  return !IsFinal(descriptor) && internal::SomeSampleCycloneCannotRead(descriptor.m_ops);
}

}  // namespace ambidex::transport
