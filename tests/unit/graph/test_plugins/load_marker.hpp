#pragma once
// A static initializer for the loader's test plugins that must never be loaded: it runs at
// dlopen, as a stale plugin's could, and writes the file named by AMBIDEX_TEST_LOAD_MARKER (when
// set), which makes a load observable to the test.
#include <cstdio>
#include <cstdlib>

namespace test_plugins {

struct LoadMarker {
  explicit LoadMarker(const char* plugin) {
    if (const char* file = std::getenv("AMBIDEX_TEST_LOAD_MARKER")) {
      if (std::FILE* f = std::fopen(file, "w")) {
        std::fprintf(f, "the static initializer of %s ran\n", plugin);
        std::fclose(f);
      }
    }
  }
};

}  // namespace test_plugins
