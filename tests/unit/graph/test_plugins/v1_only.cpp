// A plugin of ABI generation 1 (built before the layouts of ReaderBase / WriterBase and
// TerminationCondition changed): exports ambidex_plugin_v1 only, with the ABI 1 descriptor
// layout (no layout fingerprint). The loader must report "built against plugin ABI 1" from the
// file's symbol table alone, without dlopen, so neither its static initializer nor its old entry
// point runs: the initializer writes the file named by AMBIDEX_TEST_LOAD_MARKER (when set), which
// makes a load observable; calling the entry point aborts the test process.
#include <cstdint>
#include <cstdlib>

#include "tests/unit/graph/test_plugins/load_marker.hpp"

namespace {
struct V1Descriptor {  // ambidex_plugin_descriptor of ABI 1
  std::uint32_t abi_version;
  const char* name;
  std::uint32_t num_types;
  const void* types;
};

const test_plugins::LoadMarker kLoadMarker("v1_only");
}  // namespace

extern "C" __attribute__((visibility("default"))) const void* ambidex_plugin_v1(void) {
  static const V1Descriptor descriptor{1, "v1_only", 0, nullptr};
  std::abort();
  return &descriptor;
}
