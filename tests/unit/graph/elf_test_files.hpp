#pragma once
// The ELF tests' files: the test plugins, their bytes, and copies of them written to the test's
// temporary folder (shared by elf_symbols_test and elf_segments_test).
#include <elf.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/support/temp_dir.hpp"

namespace ambidex::plugin::testing {

using Bytes = std::vector<unsigned char>;

static_assert(sizeof(void*) == 8, "the image edits of the ELF tests use the 64-bit structures");

/// lib<name>.so of the test plugins.
inline std::filesystem::path TestPlugin(const std::string& name) {
  return std::filesystem::path(AMBIDEX_TEST_PLUGIN_DIR) / ("lib" + name + ".so");
}

inline Bytes ReadBytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), {});
}

/// Writes `bytes` as `name` in the test's temporary folder; returns its path.
inline std::string WriteBytes(const std::string& name, const Bytes& bytes) {
  const std::filesystem::path path = test_support::TestTempDir() / name;
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  return path.string();
}

inline Elf64_Ehdr Header(const Bytes& image) {
  Elf64_Ehdr header;
  std::memcpy(&header, image.data(), sizeof header);
  return header;
}

}  // namespace ambidex::plugin::testing
