// Fuzz target: the ELF reader that vets a plugin before dlopen() (plugin::ParseElfExports: the
// headers, the load segments and the dynamic symbol table). Contract: sorted, unique, non-empty
// symbol names; or a PluginError that names the file.
#include <algorithm>
#include <span>

#include "framework/runtime/plugin/elf_symbols.hpp"
#include "tests/fuzz/fuzz_contract.hpp"

namespace {

constexpr std::string_view kFile = "fuzz_input.so";

void CheckExports(const ambidex::plugin::ElfExports& exports) {
  const auto& names = exports.symbols;
  ambidex::fuzz::Require(
      std::adjacent_find(names.begin(), names.end(),
                         [](const auto& a, const auto& b) { return a >= b; }) == names.end(),
      "symbols that are not sorted and unique");
  ambidex::fuzz::Require(
      std::none_of(names.begin(), names.end(), [](const auto& name) { return name.empty(); }),
      "an empty symbol name");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ambidex;
  fuzz::Expect(
      [&] {
        CheckExports(plugin::ParseElfExports(std::span<const unsigned char>(data, size),
                                             std::string(kFile)));
      },
      [](std::string_view message) {
        fuzz::Require(message.find(kFile) != std::string_view::npos,
                      "a plugin error that does not name the file", message);
      });
  return 0;
}
