#pragma once
/// @file
/// A native ELF file, read with bounds-checked reads: what the plugin loader's pre-dlopen checks
/// (elf_symbols.hpp, elf_segments.hpp) share. Every read is checked against the file size first
/// and no allocation is larger than the file; a file that does not fit is a PluginError naming
/// it, never a read past the end.
#include <elf.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ambidex::plugin::elf {

// The native ELF flavour: the only one dlopen() in this process can load.
#if UINTPTR_MAX == 0xffffffffffffffffu
using Ehdr = Elf64_Ehdr;
using Phdr = Elf64_Phdr;
using Shdr = Elf64_Shdr;
using Sym = Elf64_Sym;
using Dyn = Elf64_Dyn;
using Rela = Elf64_Rela;
using Rel = Elf64_Rel;
using Addr = Elf64_Addr;
using Word = Elf64_Xword;  // the bloom filter word of DT_GNU_HASH
constexpr unsigned char kNativeClass = ELFCLASS64;
#else
using Ehdr = Elf32_Ehdr;
using Phdr = Elf32_Phdr;
using Shdr = Elf32_Shdr;
using Sym = Elf32_Sym;
using Dyn = Elf32_Dyn;
using Rela = Elf32_Rela;
using Rel = Elf32_Rel;
using Addr = Elf32_Addr;
using Word = Elf32_Word;
constexpr unsigned char kNativeClass = ELFCLASS32;
#endif

/// A file (read with pread) or a memory image; every read is checked against its size first.
class Image {
 public:
  /// A file read with pread on `fd` (data == nullptr), or `size` bytes at `data` (fd < 0).
  /// `name` names the file in every error.
  Image(std::string name, std::uint64_t size, int fd, const unsigned char* data)
      : name_(std::move(name)), size_(size), fd_(fd), data_(data) {}

  std::uint64_t size() const { return size_; }

  /// kNotAPlugin "not a shared library (truncated or corrupt ELF: <detail>)".
  [[noreturn]] void Corrupt(std::string_view detail) const;
  /// kNotAPlugin "not a shared library (<detail>)".
  [[noreturn]] void NotAnElf(std::string_view detail) const;
  /// kLoadFailed: an ELF file for another class, byte order or machine.
  [[noreturn]] void Foreign(std::string_view detail) const;

  /// Throws (Corrupt) unless `what` ([offset, offset + n)) lies inside the file.
  void Check(std::uint64_t offset, std::uint64_t n, std::string_view what) const;
  /// Checks that `what` ([offset, offset + n)) lies inside the file, then reads it.
  void Read(std::uint64_t offset, void* dst, std::size_t n, std::string_view what) const;

  template <class T>
  T Get(std::uint64_t offset, std::string_view what) const {
    T value;
    Read(offset, &value, sizeof(T), what);
    return value;
  }

  /// `count` entries of `entry_size` bytes at `offset` (the product is checked, too).
  std::vector<unsigned char> Table(std::uint64_t offset, std::uint64_t count,
                                   std::uint64_t entry_size, std::string_view what) const;

  /// The same, as `count` entries of T (entry size sizeof(T)).
  template <class T>
  std::vector<T> Entries(std::uint64_t offset, std::uint64_t count, std::string_view what) const {
    const auto bytes = Table(offset, count, sizeof(T), what);
    std::vector<T> entries(bytes.size() / sizeof(T));
    for (std::size_t i = 0; i < entries.size(); ++i) {
      std::memcpy(&entries[i], bytes.data() + i * sizeof(T), sizeof(T));
    }
    return entries;
  }

 private:
  std::string name_;
  std::uint64_t size_;
  int fd_;
  const unsigned char* data_;
};

/// The ELF header of a native shared library: the identification (magic, class, byte order,
/// version), the machine and e_type ET_DYN are checked.
/// @throws PluginError naming the file: kNotAPlugin (not ELF, not ET_DYN, too short), kLoadFailed
///   ("built for <class, byte order, machine>, this is <...>").
Ehdr NativeSharedLibraryHeader(const Image& image);

/// The program header table (checked entry size), or empty when e_phnum or e_phoff is 0.
std::vector<Phdr> ProgramHeaders(const Image& image, const Ehdr& header);

/// The section header table, or empty when there is none (e_shoff or the count 0).
std::vector<Shdr> SectionHeaders(const Image& image, const Ehdr& header);

}  // namespace ambidex::plugin::elf
