#include "framework/runtime/plugin/elf_symbols.hpp"

#include <elf.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>

#include <fmt/format.h>

#include "framework/runtime/plugin/plugin_error.hpp"

namespace ambidex::plugin {
namespace {

// The native ELF flavour: the only one dlopen() in this process can load.
#if UINTPTR_MAX == 0xffffffffffffffffu
using Ehdr = Elf64_Ehdr;
using Phdr = Elf64_Phdr;
using Shdr = Elf64_Shdr;
using Sym = Elf64_Sym;
using Dyn = Elf64_Dyn;
using Word = Elf64_Xword;  // the bloom filter word of DT_GNU_HASH
constexpr unsigned char kNativeClass = ELFCLASS64;
constexpr unsigned SymBind(unsigned char info) {
  return ELF64_ST_BIND(info);
}
constexpr unsigned SymVisibility(unsigned char other) {
  return ELF64_ST_VISIBILITY(other);
}
#else
using Ehdr = Elf32_Ehdr;
using Phdr = Elf32_Phdr;
using Shdr = Elf32_Shdr;
using Sym = Elf32_Sym;
using Dyn = Elf32_Dyn;
using Word = Elf32_Word;
constexpr unsigned char kNativeClass = ELFCLASS32;
constexpr unsigned SymBind(unsigned char info) {
  return ELF32_ST_BIND(info);
}
constexpr unsigned SymVisibility(unsigned char other) {
  return ELF32_ST_VISIBILITY(other);
}
#endif

#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
constexpr unsigned char kNativeData = ELFDATA2LSB;
#else
constexpr unsigned char kNativeData = ELFDATA2MSB;
#endif

// 0: unknown build machine, not checked (the class and byte order still are).
#if defined(__x86_64__)
constexpr unsigned kNativeMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr unsigned kNativeMachine = EM_AARCH64;
#elif defined(__i386__)
constexpr unsigned kNativeMachine = EM_386;
#elif defined(__arm__)
constexpr unsigned kNativeMachine = EM_ARM;
#elif defined(__riscv)
constexpr unsigned kNativeMachine = EM_RISCV;
#elif defined(__powerpc64__)
constexpr unsigned kNativeMachine = EM_PPC64;
#elif defined(__s390x__)
constexpr unsigned kNativeMachine = EM_S390;
#else
constexpr unsigned kNativeMachine = 0;
#endif

std::string Flavour(unsigned char elf_class, unsigned char data, unsigned machine) {
  return fmt::format("{} {} {}",
                     elf_class == ELFCLASS64   ? "64-bit"
                     : elf_class == ELFCLASS32 ? "32-bit"
                                               : "unknown-class",
                     data == ELFDATA2LSB ? "little-endian" : "big-endian", ElfMachineName(machine));
}

const char* TypeName(unsigned type) {
  switch (type) {
    case ET_EXEC:
      return "an ELF executable (ET_EXEC)";
    case ET_REL:
      return "an ELF relocatable object (ET_REL)";
    case ET_CORE:
      return "an ELF core file (ET_CORE)";
    default:
      return "an ELF file of an unknown type";
  }
}

/// A file (read with pread) or a memory image; every read is checked against its size first.
class Image {
 public:
  /// A file read with pread on `fd` (data == nullptr), or `size` bytes at `data` (fd < 0).
  Image(std::string name, std::uint64_t size, int fd, const unsigned char* data)
      : name_(std::move(name)), size_(size), fd_(fd), data_(data) {}

  std::uint64_t size() const { return size_; }

  /// kNotAPlugin "not a shared library (truncated or corrupt ELF: <detail>)".
  [[noreturn]] void Corrupt(std::string_view detail) const {
    throw PluginError(PluginErrorKind::kNotAPlugin, name_,
                      fmt::format("not a shared library (truncated or corrupt ELF: {})", detail));
  }
  [[noreturn]] void NotAnElf(std::string_view detail) const {
    throw PluginError(PluginErrorKind::kNotAPlugin, name_,
                      fmt::format("not a shared library ({})", detail));
  }

  /// kLoadFailed: an ELF file for another class, byte order or machine.
  [[noreturn]] void Foreign(std::string_view detail) const {
    throw PluginError(PluginErrorKind::kLoadFailed, name_, detail);
  }

  /// Throws unless `what` ([offset, offset + n)) lies inside the file.
  void Check(std::uint64_t offset, std::uint64_t n, std::string_view what) const {
    if (offset > size_ || n > size_ - offset) {
      Corrupt(fmt::format("{} (offset {:#x}, {} bytes) ends past the end of the file ({} bytes)",
                          what, offset, n, size_));
    }
  }

  /// Checks that `what` ([offset, offset + n)) lies inside the file, then reads it.
  void Read(std::uint64_t offset, void* dst, std::size_t n, std::string_view what) const {
    Check(offset, n, what);
    if (n == 0) return;
    if (fd_ < 0) {
      std::memcpy(dst, data_ + offset, n);
      return;
    }
    auto* out = static_cast<unsigned char*>(dst);
    std::size_t done = 0;
    while (done < n) {
      const ssize_t got = ::pread(fd_, out + done, n - done, static_cast<off_t>(offset + done));
      if (got < 0 && errno == EINTR) continue;
      if (got < 0) {
        throw PluginError(PluginErrorKind::kLoadFailed, name_,
                          fmt::format("cannot read {}: {}", what, std::strerror(errno)));
      }
      if (got == 0) Corrupt(fmt::format("the file got shorter while {} was read", what));
      done += static_cast<std::size_t>(got);
    }
  }

  template <class T>
  T Get(std::uint64_t offset, std::string_view what) const {
    T value;
    Read(offset, &value, sizeof(T), what);
    return value;
  }

  /// `count` entries of `entry_size` bytes at `offset` (the product is checked, too).
  std::vector<unsigned char> Table(std::uint64_t offset, std::uint64_t count,
                                   std::uint64_t entry_size, std::string_view what) const {
    if (entry_size != 0 && count > size_ / entry_size) {
      Corrupt(
          fmt::format("{} ({} entries of {} bytes at offset {:#x}) is larger than the file "
                      "({} bytes)",
                      what, count, entry_size, offset, size_));
    }
    const std::uint64_t n = count * entry_size;
    Check(offset, n, what);  // before the allocation: never larger than the file
    std::vector<unsigned char> bytes(static_cast<std::size_t>(n));
    Read(offset, bytes.data(), bytes.size(), what);
    return bytes;
  }

 private:
  std::string name_;
  std::uint64_t size_;
  int fd_;
  const unsigned char* data_;
};

/// The exported, defined names of `count` symbols in `syms` with names in `strings`.
std::vector<std::string> CollectSymbols(const Image& image, const std::vector<unsigned char>& syms,
                                        const std::vector<unsigned char>& strings,
                                        std::string_view table) {
  std::vector<std::string> names;
  const std::size_t count = syms.size() / sizeof(Sym);
  for (std::size_t i = 0; i < count; ++i) {
    Sym sym;
    std::memcpy(&sym, syms.data() + i * sizeof(Sym), sizeof(Sym));
    if (sym.st_shndx == SHN_UNDEF) continue;  // an import
    const unsigned bind = SymBind(sym.st_info);
    if (bind != STB_GLOBAL && bind != STB_WEAK && bind != STB_GNU_UNIQUE) continue;
    const unsigned visibility = SymVisibility(sym.st_other);
    if (visibility != STV_DEFAULT && visibility != STV_PROTECTED) continue;
    if (sym.st_name >= strings.size()) {
      image.Corrupt(fmt::format("{} symbol {}: name offset {} is past its string table ({} bytes)",
                                table, i, sym.st_name, strings.size()));
    }
    const auto* begin = strings.data() + sym.st_name;
    const auto* end =
        static_cast<const unsigned char*>(std::memchr(begin, '\0', strings.size() - sym.st_name));
    if (end == nullptr) {
      image.Corrupt(
          fmt::format("{} symbol {}: name at offset {} is not terminated inside its "
                      "string table ({} bytes)",
                      table, i, sym.st_name, strings.size()));
    }
    if (end != begin) names.emplace_back(reinterpret_cast<const char*>(begin), end - begin);
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

/// The section header table, or empty when there is none (e_shoff or the count 0).
std::vector<unsigned char> SectionHeaders(const Image& image, const Ehdr& header) {
  if (header.e_shoff == 0) return {};
  std::uint64_t count = header.e_shnum;
  if (header.e_shentsize != sizeof(Shdr)) {
    if (count == 0) return {};
    image.Corrupt(fmt::format("e_shentsize is {}, not {}", header.e_shentsize, sizeof(Shdr)));
  }
  if (count == 0) {  // extended numbering: the count is section 0's sh_size
    count = image.Get<Shdr>(header.e_shoff, "section header 0").sh_size;
    if (count == 0) return {};
  }
  return image.Table(header.e_shoff, count, sizeof(Shdr), "the section header table");
}

/// The SHT_DYNSYM table and its sh_link string table, or false when there is no SHT_DYNSYM.
bool FromSections(const Image& image, const std::vector<unsigned char>& sections,
                  std::vector<std::string>& names) {
  const std::size_t count = sections.size() / sizeof(Shdr);
  const auto section = [&](std::size_t i) {
    Shdr s;
    std::memcpy(&s, sections.data() + i * sizeof(Shdr), sizeof(Shdr));
    return s;
  };
  for (std::size_t i = 0; i < count; ++i) {
    const Shdr dynsym = section(i);
    if (dynsym.sh_type != SHT_DYNSYM) continue;
    if (dynsym.sh_entsize != sizeof(Sym)) {
      image.Corrupt(fmt::format("SHT_DYNSYM section {} has sh_entsize {}, not {}", i,
                                dynsym.sh_entsize, sizeof(Sym)));
    }
    if (dynsym.sh_size % sizeof(Sym) != 0) {
      image.Corrupt(fmt::format("SHT_DYNSYM section {} has sh_size {}, not a multiple of {}", i,
                                dynsym.sh_size, sizeof(Sym)));
    }
    if (dynsym.sh_link == SHN_UNDEF || dynsym.sh_link >= count) {
      image.Corrupt(fmt::format("SHT_DYNSYM section {} links string table section {} of {}", i,
                                dynsym.sh_link, count));
    }
    const Shdr strtab = section(dynsym.sh_link);
    if (strtab.sh_type != SHT_STRTAB) {
      image.Corrupt(
          fmt::format("SHT_DYNSYM section {} links section {} of type {}, not "
                      "SHT_STRTAB",
                      i, dynsym.sh_link, strtab.sh_type));
    }
    const auto syms = image.Table(dynsym.sh_offset, dynsym.sh_size / sizeof(Sym), sizeof(Sym),
                                  "the SHT_DYNSYM section");
    const auto strings =
        image.Table(strtab.sh_offset, strtab.sh_size, 1, "the dynamic string table section");
    names = CollectSymbols(image, syms, strings, "SHT_DYNSYM");
    return true;
  }
  return false;
}

/// The program header table (checked entry size).
std::vector<unsigned char> ProgramHeaders(const Image& image, const Ehdr& header) {
  if (header.e_phnum == 0 || header.e_phoff == 0) return {};
  if (header.e_phnum == PN_XNUM) image.Corrupt("extended program header numbering (PN_XNUM)");
  if (header.e_phentsize != sizeof(Phdr)) {
    image.Corrupt(fmt::format("e_phentsize is {}, not {}", header.e_phentsize, sizeof(Phdr)));
  }
  return image.Table(header.e_phoff, header.e_phnum, sizeof(Phdr), "the program header table");
}

/// Without section headers: PT_DYNAMIC's DT_SYMTAB and DT_STRTAB (addresses, mapped to file
/// offsets through the PT_LOAD segments), the count from DT_GNU_HASH or DT_HASH.
std::vector<std::string> FromDynamicSegment(const Image& image, const Ehdr& header) {
  const auto phdrs = ProgramHeaders(image, header);
  std::vector<Phdr> segments(phdrs.size() / sizeof(Phdr));
  if (!segments.empty()) std::memcpy(segments.data(), phdrs.data(), phdrs.size());
  const auto dynamic = std::find_if(segments.begin(), segments.end(),
                                    [](const Phdr& p) { return p.p_type == PT_DYNAMIC; });
  if (dynamic == segments.end()) {
    image.NotAnElf(
        "no dynamic symbol table: neither a SHT_DYNSYM section nor a PT_DYNAMIC "
        "segment");
  }
  const auto entries = image.Table(dynamic->p_offset, dynamic->p_filesz / sizeof(Dyn), sizeof(Dyn),
                                   "the PT_DYNAMIC segment");
  std::uint64_t symtab = 0, strtab = 0, strsz = 0, syment = 0, gnu_hash = 0, hash = 0;
  bool has_symtab = false, has_strtab = false, has_strsz = false;
  for (std::size_t i = 0; i < entries.size() / sizeof(Dyn); ++i) {
    Dyn d;
    std::memcpy(&d, entries.data() + i * sizeof(Dyn), sizeof(Dyn));
    if (d.d_tag == DT_NULL) break;
    const std::uint64_t value = d.d_un.d_val;
    switch (d.d_tag) {
      case DT_SYMTAB:
        symtab = value, has_symtab = true;
        break;
      case DT_STRTAB:
        strtab = value, has_strtab = true;
        break;
      case DT_STRSZ:
        strsz = value, has_strsz = true;
        break;
      case DT_SYMENT:
        syment = value;
        break;
      case DT_GNU_HASH:
        gnu_hash = value;
        break;
      case DT_HASH:
        hash = value;
        break;
      default:
        break;
    }
  }
  if (!has_symtab || !has_strtab || !has_strsz) {
    image.Corrupt(
        fmt::format("no section headers and PT_DYNAMIC lacks {}", !has_symtab   ? "DT_SYMTAB"
                                                                  : !has_strtab ? "DT_STRTAB"
                                                                                : "DT_STRSZ"));
  }
  if (syment != 0 && syment != sizeof(Sym)) {
    image.Corrupt(fmt::format("DT_SYMENT is {}, not {}", syment, sizeof(Sym)));
  }
  // The file offset of address `address` (its PT_LOAD segment's file part must contain it).
  const auto offset_of = [&](std::uint64_t address, std::string_view what) -> std::uint64_t {
    for (const Phdr& p : segments) {
      if (p.p_type == PT_LOAD && address >= p.p_vaddr && address - p.p_vaddr < p.p_filesz) {
        return p.p_offset + (address - p.p_vaddr);
      }
    }
    image.Corrupt(
        fmt::format("{} (address {:#x}) lies in no PT_LOAD segment of the file", what, address));
  };
  std::uint64_t count = 0;
  if (gnu_hash != 0) {
    // nbuckets, symoffset, bloom_size, bloom_shift; bloom words; buckets; chains from symoffset.
    const std::uint64_t at = offset_of(gnu_hash, "DT_GNU_HASH");
    const auto nbuckets = image.Get<std::uint32_t>(at, "the DT_GNU_HASH header");
    const auto symoffset = image.Get<std::uint32_t>(at + 4, "the DT_GNU_HASH header");
    const auto bloom_size = image.Get<std::uint32_t>(at + 8, "the DT_GNU_HASH header");
    const std::uint64_t buckets_at = at + 16 + std::uint64_t{bloom_size} * sizeof(Word);
    const auto buckets = image.Table(buckets_at, nbuckets, 4, "the DT_GNU_HASH buckets");
    std::uint32_t last = 0;
    for (std::size_t i = 0; i < nbuckets; ++i) {
      std::uint32_t b;
      std::memcpy(&b, buckets.data() + 4 * i, 4);
      last = std::max(last, b);
    }
    if (last == 0) {
      count = symoffset;
    } else {
      if (last < symoffset) {
        image.Corrupt(fmt::format("a DT_GNU_HASH bucket names symbol {} below symoffset {}", last,
                                  symoffset));
      }
      // Walk the last bucket's chain to its end bit; every read is checked against the file.
      const std::uint64_t chains_at = buckets_at + 4 * std::uint64_t{nbuckets};
      std::uint64_t index = last;
      const std::uint64_t most = image.size() / sizeof(Sym);  // a longer chain cannot fit
      while (
          (image.Get<std::uint32_t>(chains_at + 4 * (index - symoffset), "the DT_GNU_HASH chains") &
           1u) == 0) {
        if (++index > most) image.Corrupt("a DT_GNU_HASH chain has no end");
      }
      count = index + 1;
    }
  } else if (hash != 0) {
    count = image.Get<std::uint32_t>(offset_of(hash, "DT_HASH") + 4, "the DT_HASH header");
  } else {
    image.Corrupt(
        "no section headers and neither DT_GNU_HASH nor DT_HASH (the number of "
        "dynamic symbols is unknown)");
  }
  const auto syms =
      image.Table(offset_of(symtab, "DT_SYMTAB"), count, sizeof(Sym), "the DT_SYMTAB symbol table");
  const auto strings =
      image.Table(offset_of(strtab, "DT_STRTAB"), strsz, 1, "the DT_STRTAB string table");
  return CollectSymbols(image, syms, strings, "DT_SYMTAB");
}

ElfExports Parse(const Image& image) {
  static constexpr unsigned char kMagic[] = {ELFMAG0, ELFMAG1, ELFMAG2, ELFMAG3};
  if (image.size() == 0) image.NotAnElf("an empty file");
  const std::size_t head = static_cast<std::size_t>(std::min<std::uint64_t>(20, image.size()));
  unsigned char start[20] = {};
  image.Read(0, start, head, "the ELF identification");
  if (std::memcmp(start, kMagic, std::min<std::size_t>(head, 4)) != 0) {
    image.NotAnElf("not an ELF file: it does not start with \\x7fELF");
  }
  if (head < 20) {
    image.Corrupt(fmt::format("the file is {} bytes, too short for an ELF header", head));
  }
  const unsigned char* ident = start;
  const unsigned char elf_class = ident[EI_CLASS];
  const unsigned char data = ident[EI_DATA];
  if ((elf_class != ELFCLASS32 && elf_class != ELFCLASS64) ||
      (data != ELFDATA2LSB && data != ELFDATA2MSB)) {
    image.Corrupt(fmt::format("invalid ELF class {} or data encoding {}", elf_class, data));
  }
  // e_machine is at offset 18 in both classes; named in the file's own byte order.
  unsigned machine =
      data == ELFDATA2LSB ? start[18] | (start[19] << 8) : (start[18] << 8) | start[19];
  if (elf_class != kNativeClass || data != kNativeData ||
      (kNativeMachine != 0 && machine != kNativeMachine)) {
    image.Foreign(fmt::format("built for {}, this is {}", Flavour(elf_class, data, machine),
                              Flavour(kNativeClass, kNativeData, kNativeMachine)));
  }
  if (ident[EI_VERSION] != EV_CURRENT) {
    image.Corrupt(
        fmt::format("ELF identification version {}, not {}", ident[EI_VERSION], EV_CURRENT));
  }
  const auto header = image.Get<Ehdr>(0, "the ELF header");
  if (header.e_type != ET_DYN) image.NotAnElf(TypeName(header.e_type));
  ElfExports exports;
  if (!FromSections(image, SectionHeaders(image, header), exports.symbols)) {
    exports.symbols = FromDynamicSegment(image, header);
    exports.from_dynamic_segment = true;
  }
  return exports;
}

}  // namespace

bool ElfExports::Has(std::string_view name) const {
  return std::binary_search(symbols.begin(), symbols.end(), name,
                            [](std::string_view a, std::string_view b) { return a < b; });
}

std::string ElfMachineName(unsigned machine) {
  switch (machine) {
    case EM_X86_64:
      return "x86-64";
    case EM_386:
      return "x86";
    case EM_AARCH64:
      return "AArch64";
    case EM_ARM:
      return "ARM";
    case EM_RISCV:
      return "RISC-V";
    case EM_PPC:
      return "PowerPC";
    case EM_PPC64:
      return "PowerPC64";
    case EM_S390:
      return "S/390";
    case EM_MIPS:
      return "MIPS";
    case EM_SPARCV9:
      return "SPARC V9";
    default:
      return fmt::format("machine {}", machine);
  }
}

ElfExports ParseElfExports(std::span<const unsigned char> image, const std::string& name) {
  return Parse(Image(name, image.size(), -1, image.data()));
}

ElfExports ReadElfExports(const std::filesystem::path& file) {
  const std::string name = file.string();
  // O_NONBLOCK: opening a FIFO must not wait for a writer (it is then refused as not regular).
  const int fd = ::open(name.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    const int error = errno;
    if (error == ENOENT || error == ENOTDIR) {
      throw PluginError(PluginErrorKind::kFileNotFound, name, "no such file");
    }
    throw PluginError(PluginErrorKind::kLoadFailed, name,
                      fmt::format("cannot open: {}", std::strerror(error)));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    throw PluginError(PluginErrorKind::kLoadFailed, name,
                      fmt::format("cannot stat: {}", std::strerror(errno)));
  }
  if (!S_ISREG(st.st_mode)) {
    throw PluginError(PluginErrorKind::kFileNotFound, name,
                      S_ISDIR(st.st_mode) ? "a directory, not a file" : "not a regular file");
  }
  return Parse(Image(name, static_cast<std::uint64_t>(st.st_size), fd, nullptr));
}

}  // namespace ambidex::plugin
