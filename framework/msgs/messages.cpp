#include "framework/msgs/messages.hpp"

namespace ambidex::msgs {

namespace {
// Sets `seq` to n strings, the i-th value(i); strings already equal are kept (no allocation).
template <class Value>
void AssignStrings(dds_sequence_string& seq, std::uint32_t n, Value value) {
  for (std::uint32_t i = n; i < seq._length; ++i) {
    dds_free(seq._buffer[i]);
    seq._buffer[i] = nullptr;
  }
  internal::Reserve(seq, n);
  seq._length = n;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::string_view v = value(i);
    if (seq._buffer[i] != nullptr && v == seq._buffer[i]) continue;
    SetString(seq._buffer[i], v);
  }
}
}  // namespace

void Assign(dds_sequence_string& seq, std::span<const std::string> values) {
  AssignStrings(seq, static_cast<std::uint32_t>(values.size()),
                [&](std::uint32_t i) { return std::string_view(values[i]); });
}

void Assign(dds_sequence_string& seq, const dds_sequence_string& from) {
  AssignStrings(seq, from._length, [&](std::uint32_t i) { return View(from._buffer[i]); });
}

std::vector<std::string> ToStrings(const dds_sequence_string& seq) {
  std::vector<std::string> out;
  out.reserve(seq._length);
  for (std::uint32_t i = 0; i < seq._length; ++i)
    out.emplace_back(View(seq._buffer[i]));
  return out;
}

}  // namespace ambidex::msgs
