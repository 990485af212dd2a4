// Exports the entry point but claims ABI version 99.
#include "framework/plugin/plugin_abi.hpp"

extern "C" __attribute__((visibility("default"))) const ambidex_plugin_descriptor*
ambidex_plugin_v1(void) {
  static const ambidex_plugin_descriptor descriptor{99, "abi_mismatch", 0, nullptr};
  return &descriptor;
}
