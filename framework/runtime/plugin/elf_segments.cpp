#include "framework/runtime/plugin/elf_segments.hpp"

#include <algorithm>
#include <iterator>
#include <limits>
#include <optional>
#include <string>

#include <fmt/format.h>

namespace ambidex::plugin::elf {
namespace {

// glibc relocates the d_ptr entries of PT_DYNAMIC in place except where it is read-only
// (DL_RO_DYN_SECTION: MIPS, RISC-V).
#if defined(__mips__) || defined(__riscv)
constexpr unsigned kDynamicNeeds = PF_R;
#else
constexpr unsigned kDynamicNeeds = PF_R | PF_W;
#endif

constexpr std::uint64_t kMaxAddress = std::numeric_limits<Addr>::max();

std::string PermissionNames(unsigned flags) {
  std::string names;
  for (const auto& [flag, name] : {std::pair{PF_R, "PF_R"}, {PF_W, "PF_W"}, {PF_X, "PF_X"}}) {
    if ((flags & flag) == 0) continue;
    if (!names.empty()) names += "|";
    names += name;
  }
  return names;
}

/// Checks each PT_LOAD alone and their order; returns them in file order.
std::vector<Phdr> CheckLoads(const Image& image, const std::vector<Phdr>& phdrs) {
  std::vector<Phdr> loads;
  for (std::size_t i = 0; i < phdrs.size(); ++i) {
    const Phdr& p = phdrs[i];
    if (p.p_type != PT_LOAD) continue;
    const std::string name = fmt::format("program header {} (PT_LOAD)", i);
    if (p.p_filesz > p.p_memsz) {
      image.Corrupt(
          fmt::format("{}: p_filesz {:#x} exceeds p_memsz {:#x}", name, p.p_filesz, p.p_memsz));
    }
    image.Check(p.p_offset, p.p_filesz, name);
    if (p.p_memsz > kMaxAddress - p.p_vaddr) {
      image.Corrupt(fmt::format("{}: p_vaddr {:#x} + p_memsz {:#x} wraps around", name, p.p_vaddr,
                                p.p_memsz));
    }
    if (p.p_align > 1 && (p.p_align & (p.p_align - 1)) != 0) {
      image.Corrupt(fmt::format("{}: p_align {:#x} is not a power of two", name, p.p_align));
    }
    if (p.p_align > 1 && (p.p_vaddr - p.p_offset) % p.p_align != 0) {
      image.Corrupt(fmt::format("{}: p_vaddr {:#x} and p_offset {:#x} differ modulo p_align {:#x}",
                                name, p.p_vaddr, p.p_offset, p.p_align));
    }
    if (!loads.empty() && p.p_vaddr < loads.back().p_vaddr + loads.back().p_memsz) {
      image.Corrupt(fmt::format(
          "{}: p_vaddr {:#x} is below the end {:#x} of the PT_LOAD before it (load segments "
          "ascend without overlap)",
          name, p.p_vaddr, loads.back().p_vaddr + loads.back().p_memsz));
    }
    loads.push_back(p);
  }
  if (loads.empty()) image.Corrupt("no PT_LOAD segment: nothing for the dynamic loader to map");
  return loads;
}

/// The PT_LOAD whose memory holds [vaddr, vaddr + size) (size >= 1 is looked for), or nullptr.
const Phdr* LoadHolding(const std::vector<Phdr>& loads, std::uint64_t vaddr, std::uint64_t size) {
  size = std::max<std::uint64_t>(size, 1);
  for (const Phdr& load : loads) {
    if (vaddr >= load.p_vaddr && vaddr - load.p_vaddr <= load.p_memsz &&
        size <= load.p_memsz - (vaddr - load.p_vaddr)) {
      return &load;
    }
  }
  return nullptr;
}

/// Throws unless [vaddr, vaddr + memsz) lies in one PT_LOAD with the permissions `needs`, its
/// first `filesz` bytes in that PT_LOAD's file part; returns their file offset.
std::uint64_t CheckMapped(const Image& image, const std::vector<Phdr>& loads, std::string_view what,
                          std::uint64_t vaddr, std::uint64_t filesz, std::uint64_t memsz,
                          unsigned needs) {
  const Phdr* load = LoadHolding(loads, vaddr, std::max(filesz, memsz));
  if (load == nullptr) {
    image.Corrupt(fmt::format("{} (address {:#x}, {} bytes) lies in no PT_LOAD segment", what,
                              vaddr, std::max(filesz, memsz)));
  }
  const std::uint64_t into = vaddr - load->p_vaddr;
  if (filesz > 0 && (into > load->p_filesz || filesz > load->p_filesz - into)) {
    image.Corrupt(fmt::format(
        "{} (address {:#x}, {} bytes) lies past the file part of the PT_LOAD segment that maps "
        "it (p_vaddr {:#x}, p_filesz {:#x})",
        what, vaddr, filesz, load->p_vaddr, load->p_filesz));
  }
  if ((load->p_flags & needs) != needs) {
    image.Corrupt(fmt::format("{} (address {:#x}) lies in a PT_LOAD segment with {}, not {}", what,
                              vaddr, PermissionNames(load->p_flags), PermissionNames(needs)));
  }
  return load->p_offset + into;
}

/// The same, for bytes the file also places at `offset`: the PT_LOAD must map them from there.
void CheckMappedAt(const Image& image, const std::vector<Phdr>& loads, std::string_view what,
                   std::uint64_t offset, std::uint64_t vaddr, std::uint64_t filesz,
                   std::uint64_t memsz, unsigned needs) {
  const std::uint64_t mapped = CheckMapped(image, loads, what, vaddr, filesz, memsz, needs);
  if (filesz > 0 && mapped != offset) {
    image.Corrupt(fmt::format(
        "{} is at file offset {:#x}, but its PT_LOAD segment maps file offset {:#x} at its "
        "address {:#x}",
        what, offset, mapped, vaddr));
  }
}

/// Checks the segments read in memory; returns PT_DYNAMIC.
Phdr CheckContainedSegments(const Image& image, const std::vector<Phdr>& phdrs,
                            const std::vector<Phdr>& loads) {
  std::optional<std::size_t> dynamic;
  for (std::size_t i = 0; i < phdrs.size(); ++i) {
    const Phdr& p = phdrs[i];
    const std::string name = fmt::format("program header {} (type {:#x})", i, p.p_type);
    switch (p.p_type) {
      case PT_DYNAMIC:
        if (dynamic) {
          image.Corrupt(fmt::format("program headers {} and {} are both PT_DYNAMIC", *dynamic, i));
        }
        dynamic = i;
        CheckMappedAt(image, loads, name, p.p_offset, p.p_vaddr, p.p_filesz, p.p_memsz,
                      kDynamicNeeds);
        break;
      case PT_TLS:  // its initialization image; the rest (.tbss) is not mapped
        CheckMappedAt(image, loads, name, p.p_offset, p.p_vaddr, p.p_filesz, p.p_filesz, PF_R);
        break;
      case PT_GNU_RELRO:  // made read-only after relocation: part of a writable PT_LOAD
        if (p.p_memsz == 0) break;
        CheckMapped(image, loads, name, p.p_vaddr, 0, p.p_memsz, PF_R | PF_W);
        break;
      case PT_PHDR:
      case PT_INTERP:
      case PT_NOTE:
      case PT_GNU_EH_FRAME:
      case PT_GNU_PROPERTY:
        if (p.p_filesz == 0 && p.p_memsz == 0) break;
        CheckMappedAt(image, loads, name, p.p_offset, p.p_vaddr, p.p_filesz, p.p_memsz, PF_R);
        break;
      default:
        break;
    }
  }
  if (!dynamic) image.Corrupt("no PT_DYNAMIC segment: nothing for the dynamic loader to link");
  return phdrs[*dynamic];
}

/// Every allocated section inside one PT_LOAD at its own file offset, with its permissions.
void CheckSections(const Image& image, const std::vector<Shdr>& sections,
                   const std::vector<Phdr>& loads) {
  for (std::size_t i = 0; i < sections.size(); ++i) {
    const Shdr& s = sections[i];
    if ((s.sh_flags & SHF_ALLOC) == 0 || s.sh_size == 0) continue;
    const bool nobits = s.sh_type == SHT_NOBITS;
    if (nobits && (s.sh_flags & SHF_TLS) != 0) continue;  // .tbss takes no address space
    const unsigned needs = (s.sh_flags & SHF_EXECINSTR) != 0 ? PF_X
                           : (s.sh_flags & SHF_WRITE) != 0   ? PF_R | PF_W
                                                             : PF_R;
    CheckMappedAt(image, loads, fmt::format("allocated section {}", i), s.sh_offset, s.sh_addr,
                  nobits ? 0 : s.sh_size, s.sh_size, needs);
  }
}

/// The entries of PT_DYNAMIC before its DT_NULL (which must be there: glibc reads up to it).
std::vector<Dyn> DynamicEntries(const Image& image, const Phdr& dynamic) {
  std::vector<Dyn> entries = image.Entries<Dyn>(dynamic.p_offset, dynamic.p_filesz / sizeof(Dyn),
                                                "the PT_DYNAMIC segment");
  const auto end =
      std::find_if(entries.begin(), entries.end(), [](const Dyn& d) { return d.d_tag == DT_NULL; });
  if (end == entries.end()) {
    image.Corrupt(fmt::format("the PT_DYNAMIC segment ({} entries) has no DT_NULL terminator",
                              entries.size()));
  }
  entries.erase(end, entries.end());
  return entries;
}

/// The value of the last entry tagged `tag` (the one glibc uses), or nullopt.
std::optional<std::uint64_t> Value(const std::vector<Dyn>& entries, std::int64_t tag) {
  for (auto it = entries.rbegin(); it != entries.rend(); ++it) {
    if (it->d_tag == tag) return static_cast<std::uint64_t>(it->d_un.d_val);
  }
  return std::nullopt;
}

/// A table PT_DYNAMIC points to: its address tag, its size (a tag, or a fixed size when
/// size_tag is DT_NULL) and the permissions of the PT_LOAD it must lie in.
struct DynamicTable {
  std::int64_t tag;
  const char* name;
  std::int64_t size_tag;
  std::uint64_t size;
  unsigned needs;
};

constexpr DynamicTable kDynamicTables[] = {
    {DT_STRTAB, "DT_STRTAB", DT_STRSZ, 0, PF_R},
    {DT_SYMTAB, "DT_SYMTAB", DT_NULL, sizeof(Sym), PF_R},
    {DT_HASH, "DT_HASH", DT_NULL, 8, PF_R},
    {DT_GNU_HASH, "DT_GNU_HASH", DT_NULL, 16, PF_R},
    {DT_VERSYM, "DT_VERSYM", DT_NULL, 2, PF_R},
    {DT_VERDEF, "DT_VERDEF", DT_NULL, 20, PF_R},
    {DT_VERNEED, "DT_VERNEED", DT_NULL, 16, PF_R},
    {DT_RELA, "DT_RELA", DT_RELASZ, 0, PF_R},
    {DT_REL, "DT_REL", DT_RELSZ, 0, PF_R},
    {DT_JMPREL, "DT_JMPREL", DT_PLTRELSZ, 0, PF_R},
    {DT_RELR, "DT_RELR", DT_RELRSZ, 0, PF_R},
    {DT_INIT_ARRAY, "DT_INIT_ARRAY", DT_INIT_ARRAYSZ, 0, PF_R},
    {DT_FINI_ARRAY, "DT_FINI_ARRAY", DT_FINI_ARRAYSZ, 0, PF_R},
    {DT_PREINIT_ARRAY, "DT_PREINIT_ARRAY", DT_PREINIT_ARRAYSZ, 0, PF_R},
    {DT_PLTGOT, "DT_PLTGOT", DT_NULL, sizeof(Addr), PF_R},
    {DT_INIT, "DT_INIT", DT_NULL, 1, PF_X},
    {DT_FINI, "DT_FINI", DT_NULL, 1, PF_X},
};

/// The relocation type of r_info (0 is R_*_NONE on every machine: glibc skips it).
std::uint64_t RelocationType(std::uint64_t info) {
  return sizeof(Addr) == 8 ? (info & 0xffffffffu) : (info & 0xffu);
}

/// Throws unless the word a relocation of `table` writes at `address` lies in a PT_LOAD with
/// `needs` (PF_W; 0 with text relocations).
void CheckTarget(const Image& image, const std::vector<Phdr>& loads, const char* table,
                 std::uint64_t address, unsigned needs) {
  const Phdr* load = LoadHolding(loads, address, sizeof(Addr));
  if (load == nullptr || (load->p_flags & needs) != needs) {
    image.Corrupt(
        fmt::format("a {} relocation targets address {:#x}, outside every {}PT_LOAD segment", table,
                    address, needs != 0 ? "writable " : ""));
  }
}

/// Every target of the relocation table `table` (entries of type R) in a PT_LOAD with `needs`.
template <class R>
void CheckRelocations(const Image& image, const std::vector<Phdr>& loads, const char* table,
                      std::uint64_t offset, std::uint64_t size, unsigned needs) {
  const auto relocations = image.Entries<R>(offset, size / sizeof(R), table);
  for (const R& r : relocations) {
    if (RelocationType(r.r_info) != 0) CheckTarget(image, loads, table, r.r_offset, needs);
  }
}

/// Every address DT_RELR relocates (address entries, then bitmaps of the words after them).
void CheckRelr(const Image& image, const std::vector<Phdr>& loads, std::uint64_t offset,
               std::uint64_t size, unsigned needs) {
  const auto entries = image.Entries<Addr>(offset, size / sizeof(Addr), "DT_RELR");
  constexpr unsigned kBits = 8 * sizeof(Addr);
  std::uint64_t where = 0;
  const auto check = [&](std::uint64_t address) {
    CheckTarget(image, loads, "DT_RELR", address, needs);
  };
  for (const Addr entry : entries) {
    if ((entry & 1u) == 0) {
      check(entry);
      where = entry + sizeof(Addr);
      continue;
    }
    for (unsigned bit = 1; bit < kBits; ++bit) {
      if (((entry >> bit) & 1u) != 0) check(where + (bit - 1) * sizeof(Addr));
    }
    where += (kBits - 1) * sizeof(Addr);
  }
}

/// The tables PT_DYNAMIC names, and the targets of its relocations.
void CheckDynamicTables(const Image& image, const Phdr& dynamic, const std::vector<Phdr>& loads) {
  const std::vector<Dyn> entries = DynamicEntries(image, dynamic);
  const auto at =
      [&](const DynamicTable& t) -> std::optional<std::pair<std::uint64_t, std::uint64_t>> {
    const auto address = Value(entries, t.tag);
    if (!address) return std::nullopt;
    const std::uint64_t size =
        t.size_tag == DT_NULL ? t.size : Value(entries, t.size_tag).value_or(0);
    return std::pair{CheckMapped(image, loads, t.name, *address, size, size, t.needs), size};
  };
  std::optional<std::pair<std::uint64_t, std::uint64_t>> found[std::size(kDynamicTables)];
  for (std::size_t i = 0; i < std::size(kDynamicTables); ++i)
    found[i] = at(kDynamicTables[i]);
  const bool textrel = Value(entries, DT_TEXTREL).has_value() ||
                       (Value(entries, DT_FLAGS).value_or(0) & DF_TEXTREL) != 0;
  const unsigned needs = textrel ? 0 : PF_W;
  const auto table = [&](std::int64_t tag) {
    const auto it = std::find_if(std::begin(kDynamicTables), std::end(kDynamicTables),
                                 [&](const DynamicTable& t) { return t.tag == tag; });
    return found[it - std::begin(kDynamicTables)];
  };
  if (const auto rela = table(DT_RELA)) {
    CheckRelocations<Rela>(image, loads, "DT_RELA", rela->first, rela->second, needs);
  }
  if (const auto rel = table(DT_REL)) {
    CheckRelocations<Rel>(image, loads, "DT_REL", rel->first, rel->second, needs);
  }
  if (const auto jmprel = table(DT_JMPREL)) {
    const auto kind = Value(entries, DT_PLTREL).value_or(0);
    if (kind == DT_RELA) {
      CheckRelocations<Rela>(image, loads, "DT_JMPREL", jmprel->first, jmprel->second, needs);
    } else if (kind == DT_REL) {
      CheckRelocations<Rel>(image, loads, "DT_JMPREL", jmprel->first, jmprel->second, needs);
    } else {
      image.Corrupt(fmt::format("DT_PLTREL is {}, neither DT_RELA nor DT_REL", kind));
    }
  }
  if (const auto relr = table(DT_RELR)) CheckRelr(image, loads, relr->first, relr->second, needs);
}

}  // namespace

void CheckLoadSegments(const Image& image, const Ehdr& header) {
  const std::vector<Phdr> phdrs = ProgramHeaders(image, header);
  if (phdrs.empty()) image.Corrupt("no program headers: nothing for the dynamic loader to map");
  const std::vector<Phdr> loads = CheckLoads(image, phdrs);
  const Phdr dynamic = CheckContainedSegments(image, phdrs, loads);
  CheckSections(image, SectionHeaders(image, header), loads);
  CheckDynamicTables(image, dynamic, loads);
}

}  // namespace ambidex::plugin::elf
