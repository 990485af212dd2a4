// A plugin of a later ABI generation: exports ambidex_plugin_v2 only.
#include "framework/plugin/plugin_abi.hpp"

extern "C" __attribute__((visibility("default"))) const ambidex_plugin_descriptor*
ambidex_plugin_v2(void) {
  static const ambidex_plugin_descriptor descriptor{2, "future", 0, nullptr};
  return &descriptor;
}
