#pragma once
/// @file
/// A scratch folder per test process. ctest runs every TEST in its own process, many at once, so
/// a fixed file name in /tmp is a race between tests (one test reads the file another just wrote).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace ambidex::test_support {

/// <tmp>/ambidex_test_<pid>, created on first use.
inline std::filesystem::path TestTempDir() {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ambidex_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

/// Writes text to NAME in TestTempDir() and returns the path.
inline std::string WriteTempFile(const std::string& name, const std::string& text) {
  const std::filesystem::path path = TestTempDir() / name;
  std::ofstream(path) << text;
  return path.string();
}

/// The whole text of the file at `path` ("" when it cannot be read).
inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace ambidex::test_support
