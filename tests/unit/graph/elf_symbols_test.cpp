// The ELF dynamic symbol table reader that the plugin loader runs before dlopen: it lists the
// entry points of the test plugins (and not their imports), through the section headers and,
// with them stripped, through PT_DYNAMIC (DT_GNU_HASH and DT_HASH); truncated and corrupted
// copies of a good plugin give a symbol list or a PluginError naming the file, never a crash or
// a read past the end (run this binary under valgrind to see it read nothing out of bounds).
#include <dlfcn.h>
#include <elf.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "framework/runtime/plugin/elf_symbols.hpp"
#include "framework/runtime/plugin/plugin_abi.hpp"
#include "framework/runtime/plugin/plugin_error.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/unit/graph/elf_test_files.hpp"
#include "tests/unit/graph/expect_plugin_error.hpp"

namespace ambidex::plugin {
namespace {

namespace fs = std::filesystem;
using testing::Bytes;
using testing::Header;
using testing::ReadBytes;
using testing::TestPlugin;
using testing::WriteBytes;

// The image without section headers (what sstrip-like tools leave: the loader needs none).
Bytes WithoutSectionHeaders(Bytes image) {
  Elf64_Ehdr header = Header(image);
  header.e_shoff = 0;
  header.e_shnum = 0;
  header.e_shstrndx = SHN_UNDEF;
  std::memcpy(image.data(), &header, sizeof header);
  return image;
}

// The file part of the PT_DYNAMIC segment: {offset, size}.
std::pair<std::size_t, std::size_t> DynamicSegment(const Bytes& image) {
  const Elf64_Ehdr header = Header(image);
  for (std::size_t i = 0; i < header.e_phnum; ++i) {
    Elf64_Phdr ph;
    std::memcpy(&ph, image.data() + header.e_phoff + i * sizeof ph, sizeof ph);
    if (ph.p_type == PT_DYNAMIC) return {ph.p_offset, ph.p_filesz};
  }
  return {0, 0};
}

// Replaces the d_tag `from` of the PT_DYNAMIC segment by `to`; false when there is none.
bool RetagDynamic(Bytes& image, std::int64_t from, std::int64_t to) {
  const Elf64_Ehdr header = Header(image);
  for (std::size_t i = 0; i < header.e_phnum; ++i) {
    Elf64_Phdr ph;
    std::memcpy(&ph, image.data() + header.e_phoff + i * sizeof ph, sizeof ph);
    if (ph.p_type != PT_DYNAMIC) continue;
    for (std::size_t at = ph.p_offset; at + sizeof(Elf64_Dyn) <= ph.p_offset + ph.p_filesz;
         at += sizeof(Elf64_Dyn)) {
      Elf64_Dyn d;
      std::memcpy(&d, image.data() + at, sizeof d);
      if (d.d_tag == from) {
        d.d_tag = to;
        std::memcpy(image.data() + at, &d, sizeof d);
        return true;
      }
    }
  }
  return false;
}

using testing::ExpectPluginError;

bool AnyStartsWith(const std::vector<std::string>& symbols, const std::string& prefix) {
  return std::any_of(symbols.begin(), symbols.end(),
                     [&](const std::string& s) { return s.rfind(prefix, 0) == 0; });
}

TEST(ElfSymbols, ListsTheEntryPointsOfTheTestPlugins) {
  const ElfExports good = ReadElfExports(TestPlugin("good"));
  EXPECT_FALSE(good.from_dynamic_segment);
  EXPECT_TRUE(good.Has(kEntrySymbol));
  EXPECT_FALSE(good.Has("ambidex_plugin_v1"));
  EXPECT_TRUE(std::is_sorted(good.symbols.begin(), good.symbols.end()));

  const ElfExports v1 = ReadElfExports(TestPlugin("v1_only"));
  EXPECT_TRUE(v1.Has("ambidex_plugin_v1"));
  EXPECT_FALSE(v1.Has(kEntrySymbol));
  EXPECT_TRUE(ReadElfExports(TestPlugin("future_abi")).Has("ambidex_plugin_v3"));
  const ElfExports none = ReadElfExports(TestPlugin("not_a_plugin"));
  EXPECT_TRUE(none.Has("some_function"));
  EXPECT_FALSE(AnyStartsWith(none.symbols, "ambidex_plugin_v"));
}

// The imports are not listed: the undefined helper of undefined_symbol (dlopen fails on it), the
// operator new every C++ plugin imports from libstdc++, getenv / fopen of v1_only.
TEST(ElfSymbols, DoesNotListUndefinedImports) {
  const ElfExports undefined = ReadElfExports(TestPlugin("undefined_symbol"));
  EXPECT_TRUE(undefined.Has(kEntrySymbol));
  EXPECT_FALSE(AnyStartsWith(undefined.symbols, "_ZN6broken13MissingHelper"));
  EXPECT_FALSE(ReadElfExports(TestPlugin("good")).Has("_Znwm"));
  const ElfExports v1 = ReadElfExports(TestPlugin("v1_only"));
  EXPECT_FALSE(v1.Has("getenv"));
  EXPECT_FALSE(v1.Has("fopen"));
  EXPECT_FALSE(v1.Has("abort"));
}

// Every listed symbol is a definition in the plugin itself: dlsym finds it and dladdr places it
// in that file (an import would resolve into libstdc++ or libc).
TEST(ElfSymbols, EveryListedSymbolIsDefinedInThePlugin) {
  for (const char* name : {"good", "not_a_plugin", "factory_throws", "duplicate_type"}) {
    const fs::path file = TestPlugin(name);
    const ElfExports exports = ReadElfExports(file);
    ASSERT_FALSE(exports.symbols.empty()) << file;
    void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
    ASSERT_NE(handle, nullptr) << dlerror();
    for (const std::string& symbol : exports.symbols) {
      void* address = dlsym(handle, symbol.c_str());
      ASSERT_NE(address, nullptr) << symbol << " in " << file;
      Dl_info info{};
      ASSERT_NE(dladdr(address, &info), 0) << symbol;
      EXPECT_TRUE(fs::equivalent(info.dli_fname, file)) << symbol << " is in " << info.dli_fname;
    }
    dlclose(handle);
  }
}

// Without section headers the same table is found through PT_DYNAMIC and DT_GNU_HASH (the
// default hash style) or DT_HASH (not_a_plugin links both styles; its DT_GNU_HASH is hidden
// below by retagging it).
TEST(ElfSymbols, WithoutSectionHeadersTheDynamicSegmentGivesTheSameList) {
  for (const char* name : {"good", "v1_only", "undefined_symbol", "not_a_plugin"}) {
    const Bytes image = ReadBytes(TestPlugin(name));
    const ElfExports sections = ParseElfExports(image, name);
    const ElfExports dynamic = ParseElfExports(WithoutSectionHeaders(image), name);
    EXPECT_FALSE(sections.from_dynamic_segment);
    EXPECT_TRUE(dynamic.from_dynamic_segment);
    EXPECT_EQ(dynamic.symbols, sections.symbols) << name;
  }
  Bytes sysv = WithoutSectionHeaders(ReadBytes(TestPlugin("not_a_plugin")));
  ASSERT_TRUE(RetagDynamic(sysv, DT_GNU_HASH, DT_DEBUG));
  EXPECT_EQ(ParseElfExports(sysv, "sysv").symbols, std::vector<std::string>{"some_function"});
  ASSERT_TRUE(RetagDynamic(sysv, DT_HASH, DT_DEBUG));
  ExpectPluginError([&] { ParseElfExports(sysv, "no_hash.so"); }, PluginErrorKind::kNotAPlugin,
                    {"no_hash.so", "neither DT_GNU_HASH nor DT_HASH"});
}

// Truncated copies at many lengths: a list identical to the whole file's, or kNotAPlugin naming
// the file. Both with and without section headers.
TEST(ElfSymbols, TruncatedCopiesGiveAListOrAnErrorNamingTheFile) {
  const Bytes whole = ReadBytes(TestPlugin("good"));
  const std::vector<std::string> expected = ParseElfExports(whole, "whole").symbols;
  const std::size_t n = whole.size();
  ASSERT_GT(n, 16384u);
  // Every length below 16 KiB (the headers, the dynamic tables, the hash table); then every
  // 4093 bytes; then every 13 bytes of the last 4 KiB and every one of the last 64 (the section
  // header table). Each copy is exactly that long (valgrind sees a read past it).
  std::vector<std::size_t> lengths;
  for (std::size_t length = 0; length < 16384; ++length)
    lengths.push_back(length);
  for (std::size_t length = 16384; length < n - 4096; length += 4093)
    lengths.push_back(length);
  for (std::size_t length = n - 4096; length < n - 64; length += 13)
    lengths.push_back(length);
  for (std::size_t length = n - 64; length <= n; ++length)
    lengths.push_back(length);
  for (const bool stripped : {false, true}) {
    const Bytes image = stripped ? WithoutSectionHeaders(whole) : whole;
    std::size_t listed = 0, refused = 0, max_refused = 0, min_listed = n + 1;
    for (const std::size_t length : lengths) {
      // A copy of exactly `length` bytes, so that a read past it is an error valgrind sees.
      const Bytes copy(image.begin(), image.begin() + static_cast<std::ptrdiff_t>(length));
      const std::string name = fmt::format("good_truncated_at_{}.so", length);
      try {
        EXPECT_EQ(ParseElfExports(copy, name).symbols, expected) << name;
        ++listed;
        min_listed = std::min(min_listed, length);
      } catch (const PluginError& e) {
        EXPECT_EQ(e.kind(), PluginErrorKind::kNotAPlugin) << e.what();
        EXPECT_EQ(e.path(), name);
        EXPECT_EQ(std::string(e.what()).rfind(name + ": not an Ambidex plugin: not a shared "
                                                     "library (",
                                              0),
                  0u)
            << e.what();
        ++refused;
        max_refused = std::max(max_refused, length);
      }
    }
    EXPECT_GE(listed, 1u);  // the whole file at least
    EXPECT_GE(refused, 1u);
    // A prefix that lists makes every longer prefix list (the reader reads the same bytes).
    EXPECT_LT(max_refused, min_listed);
    if (!stripped) {
      // The section header table ends the file: every shorter prefix is refused.
      const Elf64_Ehdr header = Header(whole);
      ASSERT_EQ(header.e_shoff + std::uint64_t{header.e_shnum} * sizeof(Elf64_Shdr), n);
      EXPECT_EQ(listed, 1u);
    }
  }
}

// Random byte flips (fixed seed) in the headers and the dynamic tables near the start, the
// PT_DYNAMIC segment and the section header table at the end, with and without section headers:
// never a crash, never another exception; a list or an error naming the file.
TEST(ElfSymbols, RandomByteFlipsGiveAListOrAnErrorNamingTheFile) {
  const Bytes whole = ReadBytes(TestPlugin("good"));
  const std::size_t n = whole.size();
  ASSERT_GT(n, 16384u);
  const auto [dynamic_at, dynamic_size] = DynamicSegment(whole);
  ASSERT_GT(dynamic_size, 0u);
  std::mt19937 rng(20261221);
  std::size_t listed = 0, refused = 0;
  for (int round = 0; round < 4000; ++round) {
    Bytes copy = round % 2 == 0 ? whole : WithoutSectionHeaders(whole);
    const int flips = 1 + static_cast<int>(rng() % 8);
    for (int f = 0; f < flips; ++f) {
      const unsigned region = rng() % 3;
      const std::size_t at = region == 0   ? rng() % 16384
                             : region == 1 ? dynamic_at + rng() % dynamic_size
                                           : n - 1 - rng() % 4096;
      copy[at] ^= static_cast<unsigned char>(1u << (rng() % 8));
    }
    const std::string name = fmt::format("good_flipped_{}.so", round);
    try {
      const ElfExports exports = ParseElfExports(copy, name);
      EXPECT_TRUE(std::is_sorted(exports.symbols.begin(), exports.symbols.end()));
      ++listed;
    } catch (const PluginError& e) {
      EXPECT_EQ(e.path(), name);
      EXPECT_EQ(std::string(e.what()).rfind(name + ": ", 0), 0u) << e.what();
      ++refused;
    }
  }
  // Both outcomes occur (most flips land in bytes the reader does not look at).
  EXPECT_GT(listed, 0u);
  EXPECT_GT(refused, 0u);
}

// The same through the file path (pread): truncated files, and what is not an ELF file at all.
TEST(ElfSymbols, FilesThatAreNotSharedLibraries) {
  const Bytes whole = ReadBytes(TestPlugin("good"));
  for (const std::size_t length : {std::size_t{1}, std::size_t{4}, std::size_t{19}, std::size_t{63},
                                   std::size_t{2000}, whole.size() - 1}) {
    const std::string file = WriteBytes(fmt::format("truncated_{}.so", length),
                                        Bytes(whole.begin(), whole.begin() + length));
    ExpectPluginError([&] { ReadElfExports(file); }, PluginErrorKind::kNotAPlugin,
                      {file + ": not an Ambidex plugin: not a shared library (truncated or "
                              "corrupt ELF: "});
  }
  const std::string text = test_support::WriteTempFile("text.so", "this is text, not ELF\n");
  ExpectPluginError([&] { ReadElfExports(text); }, PluginErrorKind::kNotAPlugin,
                    {text, "not an ELF file"});
  const std::string empty = test_support::WriteTempFile("empty.so", "");
  ExpectPluginError([&] { ReadElfExports(empty); }, PluginErrorKind::kNotAPlugin,
                    {empty, "an empty file"});
  const fs::path dir = test_support::TestTempDir();
  ExpectPluginError([&] { ReadElfExports(dir); }, PluginErrorKind::kFileNotFound,
                    {dir.string(), "a directory, not a file"});
  ExpectPluginError([&] { ReadElfExports(dir / "missing.so"); }, PluginErrorKind::kFileNotFound,
                    {(dir / "missing.so").string(), "no such file"});
  const fs::path fifo = dir / "fifo.so";
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  ExpectPluginError([&] { ReadElfExports(fifo); }, PluginErrorKind::kFileNotFound,
                    {fifo.string(), "not a regular file"});
}

// Another ELF class, byte order or machine is named against this one's.
TEST(ElfSymbols, ForeignElfNamesBothMachines) {
  Elf32_Ehdr header32{};
  std::memcpy(header32.e_ident, ELFMAG, SELFMAG);
  header32.e_ident[EI_CLASS] = ELFCLASS32;
  header32.e_ident[EI_DATA] = ELFDATA2LSB;
  header32.e_ident[EI_VERSION] = EV_CURRENT;
  header32.e_type = ET_DYN;
  header32.e_machine = EM_386;
  header32.e_version = EV_CURRENT;
  header32.e_ehsize = sizeof header32;
  Bytes image32(sizeof header32);
  std::memcpy(image32.data(), &header32, sizeof header32);
  const std::string file32 = WriteBytes("libx86_32.so", image32);
#if defined(__x86_64__)
  const std::string native = "64-bit little-endian x86-64";
#else
  const std::string native = "this is";
#endif
  ExpectPluginError([&] { ReadElfExports(file32); }, PluginErrorKind::kLoadFailed,
                    {file32, "built for 32-bit little-endian x86, this is", native});

  Bytes good = ReadBytes(TestPlugin("good"));
  Bytes big = good;
  big[EI_DATA] = ELFDATA2MSB;
  ExpectPluginError([&] { ParseElfExports(big, "big.so"); }, PluginErrorKind::kLoadFailed,
                    {"big.so", "built for 64-bit big-endian", native});
  Bytes other = good;
  const std::uint16_t machine = Header(good).e_machine == EM_AARCH64 ? EM_X86_64 : EM_AARCH64;
  std::memcpy(other.data() + offsetof(Elf64_Ehdr, e_machine), &machine, sizeof machine);
  ExpectPluginError([&] { ParseElfExports(other, "other.so"); }, PluginErrorKind::kLoadFailed,
                    {"other.so", "built for 64-bit little-endian " + ElfMachineName(machine),
                     "this is 64-bit little-endian " + ElfMachineName(Header(good).e_machine)});
  EXPECT_EQ(ElfMachineName(EM_X86_64), "x86-64");
  EXPECT_EQ(ElfMachineName(4242), "machine 4242");
}

}  // namespace
}  // namespace ambidex::plugin
