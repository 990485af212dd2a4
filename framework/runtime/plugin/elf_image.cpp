#include "framework/runtime/plugin/elf_image.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>

#include <fmt/format.h>

#include "framework/runtime/plugin/elf_symbols.hpp"
#include "framework/runtime/plugin/plugin_error.hpp"

namespace ambidex::plugin::elf {
namespace {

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

}  // namespace

void Image::Corrupt(std::string_view detail) const {
  throw PluginError(PluginErrorKind::kNotAPlugin, name_,
                    fmt::format("not a shared library (truncated or corrupt ELF: {})", detail));
}

void Image::NotAnElf(std::string_view detail) const {
  throw PluginError(PluginErrorKind::kNotAPlugin, name_,
                    fmt::format("not a shared library ({})", detail));
}

void Image::Foreign(std::string_view detail) const {
  throw PluginError(PluginErrorKind::kLoadFailed, name_, detail);
}

void Image::Check(std::uint64_t offset, std::uint64_t n, std::string_view what) const {
  if (offset > size_ || n > size_ - offset) {
    Corrupt(fmt::format("{} (offset {:#x}, {} bytes) ends past the end of the file ({} bytes)",
                        what, offset, n, size_));
  }
}

void Image::Read(std::uint64_t offset, void* dst, std::size_t n, std::string_view what) const {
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

std::vector<unsigned char> Image::Table(std::uint64_t offset, std::uint64_t count,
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

Ehdr NativeSharedLibraryHeader(const Image& image) {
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
  return header;
}

std::vector<Phdr> ProgramHeaders(const Image& image, const Ehdr& header) {
  if (header.e_phnum == 0 || header.e_phoff == 0) return {};
  if (header.e_phnum == PN_XNUM) image.Corrupt("extended program header numbering (PN_XNUM)");
  if (header.e_phentsize != sizeof(Phdr)) {
    image.Corrupt(fmt::format("e_phentsize is {}, not {}", header.e_phentsize, sizeof(Phdr)));
  }
  return image.Entries<Phdr>(header.e_phoff, header.e_phnum, "the program header table");
}

std::vector<Shdr> SectionHeaders(const Image& image, const Ehdr& header) {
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
  return image.Entries<Shdr>(header.e_shoff, count, "the section header table");
}

}  // namespace ambidex::plugin::elf
