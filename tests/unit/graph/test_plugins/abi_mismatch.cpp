// Exports the current entry point but its descriptor claims ABI version 99 (the loader reads only
// the first field before it rejects it).
#include "framework/runtime/plugin/plugin_abi.hpp"

extern "C" __attribute__((visibility("default"))) const ambidex_plugin_descriptor*
ambidex_plugin_v2(void) {
  static const ambidex_plugin_descriptor descriptor{99, 0, "abi_mismatch", 0, nullptr};
  return &descriptor;
}
