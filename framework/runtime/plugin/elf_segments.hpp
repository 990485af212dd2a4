#pragma once
/// @file
/// The pre-dlopen check that a native shared library's program headers describe an image the
/// dynamic loader can map and link without touching memory it did not map: glibc's dlopen
/// trusts them, and a file whose program headers are corrupt (its ELF and section headers
/// intact) otherwise kills the process inside dlopen with SIGSEGV or SIGBUS.
///
/// Checked, each against the file size before it is read (elf_image.hpp):
/// - the PT_LOAD segments: at least one; each one's file part inside the file, p_filesz at most
///   p_memsz, its memory not wrapping around, p_align 0, 1 or a power of two with p_vaddr and
///   p_offset congruent modulo it; ascending p_vaddr without overlap;
/// - the segments the loader, the unwinder or dl_iterate_phdr read in memory (PT_DYNAMIC,
///   PT_PHDR, PT_INTERP, PT_NOTE, PT_TLS's image, PT_GNU_EH_FRAME, PT_GNU_PROPERTY): inside one
///   PT_LOAD, at the file offset that PT_LOAD maps there; PT_GNU_RELRO inside a writable one
///   (glibc makes its pages read-only after relocation: elsewhere that would be code);
/// - PT_DYNAMIC: exactly one, readable (and writable where glibc relocates it in place),
///   terminated by DT_NULL; the tables it names (strings, symbols, hashes, versions, relocations,
///   init/fini arrays) inside the file part of a readable PT_LOAD, DT_INIT / DT_FINI in an
///   executable one; every relocation's target inside a writable PT_LOAD (any PT_LOAD with
///   DT_TEXTREL);
/// - with section headers: every allocated section inside one PT_LOAD at its own file offset,
///   with the permissions its flags need (SHF_WRITE: PF_W, SHF_EXECINSTR: PF_X, else PF_R).
/// What is not checked: the contents of code and data (a file can still be a well-formed
/// library that crashes when its code runs).
#include "framework/runtime/plugin/elf_image.hpp"

namespace ambidex::plugin::elf {

/// @throws PluginError naming the file, kNotAPlugin "not a shared library (truncated or corrupt
///   ELF: <the segment, section or dynamic entry and what about it does not fit>)".
void CheckLoadSegments(const Image& image, const Ehdr& header);

}  // namespace ambidex::plugin::elf
