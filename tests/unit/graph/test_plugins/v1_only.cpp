// A plugin of ABI generation 1 (built before the layouts of ReaderBase / WriterBase and
// TerminationCondition changed): exports ambidex_plugin_v1 only, with the ABI 1 descriptor
// layout (no layout fingerprint). The loader must report "built against plugin ABI 1" from the
// symbol alone and never call the old entry point: calling it aborts the test process.
#include <cstdint>
#include <cstdlib>

namespace {
struct V1Descriptor {  // ambidex_plugin_descriptor of ABI 1
  std::uint32_t abi_version;
  const char* name;
  std::uint32_t num_types;
  const void* types;
};
}  // namespace

extern "C" __attribute__((visibility("default"))) const void* ambidex_plugin_v1(void) {
  static const V1Descriptor descriptor{1, "v1_only", 0, nullptr};
  std::abort();
  return &descriptor;
}
