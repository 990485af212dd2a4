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

#include "framework/runtime/plugin/elf_image.hpp"
#include "framework/runtime/plugin/elf_segments.hpp"
#include "framework/runtime/plugin/plugin_error.hpp"

namespace ambidex::plugin {
namespace {

using elf::Dyn;
using elf::Ehdr;
using elf::Image;
using elf::Phdr;
using elf::Shdr;
using elf::Sym;
using elf::Word;

#if UINTPTR_MAX == 0xffffffffffffffffu
constexpr unsigned SymBind(unsigned char info) {
  return ELF64_ST_BIND(info);
}
constexpr unsigned SymVisibility(unsigned char other) {
  return ELF64_ST_VISIBILITY(other);
}
constexpr unsigned SymType(unsigned char info) {
  return ELF64_ST_TYPE(info);
}
#else
constexpr unsigned SymBind(unsigned char info) {
  return ELF32_ST_BIND(info);
}
constexpr unsigned SymVisibility(unsigned char other) {
  return ELF32_ST_VISIBILITY(other);
}
constexpr unsigned SymType(unsigned char info) {
  return ELF32_ST_TYPE(info);
}
#endif

/// An exported object that may be a constant (ElfExports::constants).
struct ObjectSymbol {
  std::string name;
  std::uint64_t address = 0;
  std::uint64_t size = 0;
};

/// The exported, defined names of `count` symbols in `syms` with names in `strings`; the small
/// objects among them go to `objects`.
std::vector<std::string> CollectSymbols(const Image& image, const std::vector<unsigned char>& syms,
                                        const std::vector<unsigned char>& strings,
                                        std::string_view table,
                                        std::vector<ObjectSymbol>& objects) {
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
    if (end == begin) continue;
    names.emplace_back(reinterpret_cast<const char*>(begin), end - begin);
    if (SymType(sym.st_info) == STT_OBJECT && sym.st_size >= 1 && sym.st_size <= 8)
      objects.push_back({names.back(), sym.st_value, sym.st_size});
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

/// The SHT_DYNSYM table and its sh_link string table, or false when there is no SHT_DYNSYM.
bool FromSections(const Image& image, const std::vector<Shdr>& sections,
                  std::vector<std::string>& names, std::vector<ObjectSymbol>& objects) {
  const std::size_t count = sections.size();
  const auto section = [&](std::size_t i) { return sections[i]; };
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
    names = CollectSymbols(image, syms, strings, "SHT_DYNSYM", objects);
    return true;
  }
  return false;
}

/// Without section headers: PT_DYNAMIC's DT_SYMTAB and DT_STRTAB (addresses, mapped to file
/// offsets through the PT_LOAD segments), the count from DT_GNU_HASH or DT_HASH.
std::vector<std::string> FromDynamicSegment(const Image& image, const Ehdr& header,
                                            std::vector<ObjectSymbol>& objects) {
  const std::vector<Phdr> segments = elf::ProgramHeaders(image, header);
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
  return CollectSymbols(image, syms, strings, "DT_SYMTAB", objects);
}

/// The bytes of each object that lies in the file part of a PT_LOAD segment (not .bss).
void ReadConstants(const Image& image, const Ehdr& header, const std::vector<ObjectSymbol>& objects,
                   ElfExports& exports) {
  const std::vector<Phdr> segments = elf::ProgramHeaders(image, header);
  for (const ObjectSymbol& o : objects) {
    for (const Phdr& p : segments) {
      if (p.p_type != PT_LOAD || o.address < p.p_vaddr) continue;
      const std::uint64_t into = o.address - p.p_vaddr;
      if (into > p.p_filesz || o.size > p.p_filesz - into) continue;
      std::uint64_t value = 0;  // native byte order (only native files are read)
      image.Read(p.p_offset + into, &value, static_cast<std::size_t>(o.size), o.name);
      exports.constants.emplace(o.name, value);
      break;
    }
  }
}

ElfExports Parse(const Image& image) {
  const Ehdr header = elf::NativeSharedLibraryHeader(image);
  elf::CheckLoadSegments(image, header);
  ElfExports exports;
  std::vector<ObjectSymbol> objects;
  if (!FromSections(image, elf::SectionHeaders(image, header), exports.symbols, objects)) {
    objects.clear();
    exports.symbols = FromDynamicSegment(image, header, objects);
    exports.from_dynamic_segment = true;
  }
  ReadConstants(image, header, objects, exports);
  return exports;
}

}  // namespace

bool ElfExports::Has(std::string_view name) const {
  return std::binary_search(symbols.begin(), symbols.end(), name,
                            [](std::string_view a, std::string_view b) { return a < b; });
}

std::optional<std::uint64_t> ElfExports::Constant(std::string_view name) const {
  const auto it = constants.find(name);
  if (it == constants.end()) return std::nullopt;
  return it->second;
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
