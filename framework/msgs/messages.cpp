#include "framework/msgs/messages.hpp"

namespace ambidex::msgs {

void Assign(dds_sequence_string& seq, std::span<const std::string> values) {
  const auto n = static_cast<std::uint32_t>(values.size());
  for (std::uint32_t i = n; i < seq._length; ++i) {
    dds_free(seq._buffer[i]);
    seq._buffer[i] = nullptr;
  }
  internal::Reserve(seq, n);
  seq._length = n;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (seq._buffer[i] != nullptr && values[i] == seq._buffer[i]) continue;  // no allocation
    SetString(seq._buffer[i], values[i]);
  }
}

std::vector<std::string> ToStrings(const dds_sequence_string& seq) {
  std::vector<std::string> out;
  out.reserve(seq._length);
  for (std::uint32_t i = 0; i < seq._length; ++i)
    out.emplace_back(View(seq._buffer[i]));
  return out;
}

}  // namespace ambidex::msgs
