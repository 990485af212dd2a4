// The current entry point and ABI version, but a layout fingerprint that is not this
// framework's (what a plugin built against headers whose boundary types changed layout without
// a version bump carries): the loader must reject it naming the file and both fingerprints.
#include "framework/runtime/plugin/plugin_abi.hpp"

extern "C" __attribute__((visibility("default"))) const ambidex_plugin_descriptor*
ambidex_plugin_v2(void) {
  static const ambidex_plugin_descriptor descriptor{
      ambidex::plugin::kAbiVersion, 0x0123456789abcdefull, "wrong_fingerprint", 0, nullptr};
  return &descriptor;
}
