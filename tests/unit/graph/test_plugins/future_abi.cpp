// A plugin of a later ABI generation: exports ambidex_plugin_v3 only.
#include <cstdint>

namespace {
struct FutureDescriptor {
  std::uint32_t abi_version;
};
}  // namespace

extern "C" __attribute__((visibility("default"))) const void* ambidex_plugin_v3(void) {
  static const FutureDescriptor descriptor{3};
  return &descriptor;
}
