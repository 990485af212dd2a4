#pragma once
// The plugin tests' one check of a refusal: the PluginError kind and the words its message must
// carry (the file's name, the ABI versions, ...), shared by plugin_test and elf_symbols_test.
#include <initializer_list>
#include <string>

#include <gtest/gtest.h>

#include "framework/runtime/plugin/plugin_error.hpp"

namespace ambidex::plugin::testing {

/// Runs `fn`; expects a PluginError of `kind` whose message contains every one of `needles`.
template <class Fn>
void ExpectPluginError(Fn fn, PluginErrorKind kind, std::initializer_list<std::string> needles) {
  try {
    fn();
    ADD_FAILURE() << "no PluginError thrown";
  } catch (const PluginError& e) {
    EXPECT_EQ(e.kind(), kind) << e.what();
    for (const auto& n : needles)
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos) << e.what() << "\n lacks: " << n;
  }
}

}  // namespace ambidex::plugin::testing
