#pragma once
/// @file
/// The exported symbols of a shared library, read from its file without dlopen(): the plugin
/// loader checks a plugin's entry points (plugin_abi.hpp, planner_abi.hpp) BEFORE dlopen() runs
/// the plugin's static initializers and loads its dependencies, so a stale plugin (one that
/// exports only `ambidex_plugin_v1`) is refused without running any of its code.
///
/// The table read is the dynamic symbol table, the one the dynamic linker and dlsym() use: the
/// SHT_DYNSYM section and the string table its sh_link names; when the section headers are
/// stripped (e_shoff or e_shnum 0, or no SHT_DYNSYM section; the loader never needs them), the
/// PT_DYNAMIC segment's DT_SYMTAB / DT_STRTAB / DT_STRSZ, with the symbol count from DT_GNU_HASH
/// or DT_HASH. Only the native ELF class, byte order and machine are read (dlopen() could not
/// load anything else). Every offset, size and count is checked against the file size before it
/// is read: a truncated or corrupt file is a PluginError naming the file, never a read past the
/// end. No allocation is larger than the file.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ambidex::plugin {

/// The defined, exported symbols of an ELF file's dynamic symbol table.
struct ElfExports {
  /// Sorted, unique names of the symbols with binding global, weak or GNU unique, visibility
  /// default or protected and st_shndx != SHN_UNDEF: what dlsym() can find in the library
  /// itself. Its imports (undefined symbols) are not listed.
  std::vector<std::string> symbols;
  /// True when the table was found through PT_DYNAMIC because there are no section headers or
  /// no SHT_DYNSYM section.
  bool from_dynamic_segment = false;

  /// The value of each exported object symbol of 1 to 8 bytes whose bytes the file holds (in a
  /// PT_LOAD segment's file part), read as a native integer: constants such as the layout
  /// fingerprint AMBIDEX_REGISTER_PLUGIN exports, readable before anything of the file runs.
  std::map<std::string, std::uint64_t, std::less<>> constants;

  /// Whether `name` is one of `symbols`.
  bool Has(std::string_view name) const;
  /// The constant `name`, if the file exports one.
  std::optional<std::uint64_t> Constant(std::string_view name) const;
};

/// Reads the exported symbols of `file` with plain file I/O (pread; nothing of it runs).
/// @throws PluginError naming the file: kFileNotFound (no such file, not a regular file),
///   kNotAPlugin ("not a shared library (...)": not ELF, an ELF file that is not ET_DYN, or
///   truncated / corrupt, with the table or field that does not fit), kLoadFailed ("built for
///   <class, byte order, machine>, this is <...>"; or the file cannot be read).
ElfExports ReadElfExports(const std::filesystem::path& file);

/// The same on a file image in memory; `name` names it in errors (the tests feed truncated and
/// corrupted images through this without writing thousands of files).
ElfExports ParseElfExports(std::span<const unsigned char> image, const std::string& name);

/// An ELF e_machine as messages spell it: "x86-64", "AArch64", "x86", ... or "machine 1234".
std::string ElfMachineName(unsigned machine);

}  // namespace ambidex::plugin
