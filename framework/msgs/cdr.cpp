#include "framework/msgs/cdr.hpp"

#include "framework/runtime/transport/cdr_stream.hpp"

namespace ambidex::msgs {

void DecodeCdr(const MessageCodec& codec, std::span<const std::uint8_t> cdr, void* sample) {
  std::vector<std::uint64_t> scratch;
  DecodeCdr(codec, cdr, sample, scratch);
}

void DecodeCdr(const MessageCodec& codec, std::span<const std::uint8_t> cdr, void* sample,
               std::vector<std::uint64_t>& scratch) {
  transport::ReadCdr(*codec.descriptor, codec.type_name, cdr, sample, scratch);
}

std::vector<std::uint8_t> EncodeCdr(const MessageCodec& codec, const void* sample) {
  return transport::WriteCdr(*codec.descriptor, sample);
}

}  // namespace ambidex::msgs
