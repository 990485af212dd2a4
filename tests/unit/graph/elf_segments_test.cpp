// The loader's pre-dlopen check of the program headers (elf_segments.hpp): copies of a good test
// plugin whose program headers are corrupt while the ELF and section headers are intact are
// refused by PluginLibrary::Open with a PluginError naming the file, before dlopen (which
// otherwise dies inside the dynamic loader with SIGSEGV or SIGBUS). Each copy is opened in a
// child process, so that a dlopen that crashes fails the test instead of killing it.
#include <elf.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "framework/runtime/plugin/plugin_error.hpp"
#include "framework/runtime/plugin/plugin_library.hpp"
#include "tests/unit/graph/elf_test_files.hpp"

namespace ambidex::plugin {
namespace {

using testing::Bytes;
using testing::Header;
using testing::ReadBytes;
using testing::TestPlugin;
using testing::WriteBytes;

/// How opening a file in a child process ended.
struct Outcome {
  /// kRefused: a PluginError; kOtherError: another exception.
  enum Kind { kOpened, kRefused, kOtherError, kSignal, kHang } kind;
  int signal = 0;
  std::string message;  ///< the PluginError's what() when refused
};

/// Opens `file` with PluginLibrary::Open in a forked child (killed after 20 s).
Outcome OpenInChild(const std::string& file) {
  int out[2];
  if (::pipe(out) != 0) return {Outcome::kOtherError, 0, "pipe failed"};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(out[0]);
    ::alarm(20);
    int code = 0;
    std::string message;
    try {
      PluginLibrary::Open(file);
    } catch (const PluginError& e) {
      message = e.what();
      code = 3;
    } catch (...) {
      code = 4;
    }
    (void)!::write(out[1], message.data(), message.size());
    ::_exit(code);
  }
  ::close(out[1]);
  std::string message;
  char buffer[512];
  for (ssize_t n; (n = ::read(out[0], buffer, sizeof buffer)) > 0;)
    message.append(buffer, n);
  ::close(out[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) {
    return {WTERMSIG(status) == SIGALRM ? Outcome::kHang : Outcome::kSignal, WTERMSIG(status), ""};
  }
  const int code = WEXITSTATUS(status);
  return {code == 0   ? Outcome::kOpened
          : code == 3 ? Outcome::kRefused
                      : Outcome::kOtherError,
          0, message};
}

Elf64_Phdr ProgramHeader(const Bytes& image, std::size_t i) {
  Elf64_Phdr ph;
  std::memcpy(&ph, image.data() + Header(image).e_phoff + i * sizeof ph, sizeof ph);
  return ph;
}

void SetProgramHeader(Bytes& image, std::size_t i, const Elf64_Phdr& ph) {
  std::memcpy(image.data() + Header(image).e_phoff + i * sizeof ph, &ph, sizeof ph);
}

/// The index of the `nth` program header of type `type` (-1: none).
int FindSegment(const Bytes& image, std::uint32_t type, int nth = 0) {
  for (std::size_t i = 0; i < Header(image).e_phnum; ++i) {
    if (ProgramHeader(image, i).p_type == type && nth-- == 0) return static_cast<int>(i);
  }
  return -1;
}

/// The good plugin with the `nth` segment of `type` changed by `edit`.
Bytes Edited(std::uint32_t type, int nth, const std::function<void(Elf64_Phdr&)>& edit) {
  Bytes image = ReadBytes(TestPlugin("good"));
  const int i = FindSegment(image, type, nth);
  EXPECT_GE(i, 0) << "no segment of type " << type;
  if (i < 0) return image;
  Elf64_Phdr ph = ProgramHeader(image, i);
  edit(ph);
  SetProgramHeader(image, i, ph);
  return image;
}

std::string Describe(const Outcome& o) {
  switch (o.kind) {
    case Outcome::kOpened:
      return "opened";
    case Outcome::kRefused:
      return "refused: " + o.message;
    case Outcome::kOtherError:
      return "another error: " + o.message;
    case Outcome::kSignal:
      return fmt::format("killed by signal {} ({})", o.signal, strsignal(o.signal));
    case Outcome::kHang:
      return "hung";
  }
  return "?";
}

TEST(ElfSegments, TheGoodPluginOpens) {
  const std::string file = WriteBytes("libgood_copy.so", ReadBytes(TestPlugin("good")));
  const Outcome o = OpenInChild(file);
  EXPECT_EQ(o.kind, Outcome::kOpened) << Describe(o);
}

// Each corruption the hostile probe's class contains (each one killed dlopen with SIGSEGV or
// SIGBUS before the check): refused, naming the file and what does not fit.
TEST(ElfSegments, CorruptProgramHeadersAreRefusedNamingTheFile) {
  // The good plugin's load segments: 0 R (headers, dynsym), 1 R+X (text), 2 R (rodata),
  // 3 R+W (relro, .dynamic, data, bss).
  struct Case {
    const char* name;
    Bytes image;
    const char* expected;
  };
  // Where the text segment starts, in this build (its layout differs between builds).
  const Bytes good = ReadBytes(TestPlugin("good"));
  const Elf64_Phdr text = ProgramHeader(good, FindSegment(good, PT_LOAD, 1));
  const std::vector<Case> cases = {
      {"text_load_retyped", Edited(PT_LOAD, 1, [](auto& p) { p.p_type = PT_NULL; }),
       "lies in no PT_LOAD segment"},
      {"data_load_retyped", Edited(PT_LOAD, 3, [](auto& p) { p.p_type = PT_NOTE; }),
       "lies in no PT_LOAD segment"},
      {"data_offset_shifted", Edited(PT_LOAD, 3, [](auto& p) { p.p_offset -= 0x1000; }),
       "but its PT_LOAD segment maps file offset"},
      {"text_offset_shifted", Edited(PT_LOAD, 1, [](auto& p) { p.p_offset += 0x1000; }),
       "but its PT_LOAD segment maps file offset"},
      {"data_vaddr_shifted", Edited(PT_LOAD, 3, [](auto& p) { p.p_vaddr += 0x1000; }),
       "lies in no PT_LOAD segment"},
      {"load_past_the_end", Edited(PT_LOAD, 0, [](auto& p) { p.p_offset += 0x200000; }),
       "ends past the end of the file"},
      {"filesz_above_memsz", Edited(PT_LOAD, 3, [](auto& p) { p.p_filesz = p.p_memsz + 0x1000; }),
       "exceeds p_memsz"},
      {"data_filesz_zero", Edited(PT_LOAD, 3, [](auto& p) { p.p_filesz = 0; }),
       "past the file part of the PT_LOAD segment"},
      {"memsz_wraps", Edited(PT_LOAD, 3, [](auto& p) { p.p_memsz = ~std::uint64_t{0}; }),
       "wraps around"},
      {"loads_overlap", Edited(PT_LOAD, 2, [](auto& p) { p.p_memsz = 0x200000; }), "below the end"},
      {"loads_out_of_order", Edited(PT_LOAD, 0, [](auto& p) { p.p_vaddr = 0x100000; }),
       "below the end"},
      {"relro_in_text",
       Edited(PT_GNU_RELRO, 0,
              [&](auto& p) {
                p.p_vaddr = text.p_vaddr;
                p.p_memsz = p.p_filesz = std::min(p.p_memsz, text.p_memsz);
              }),
       "with PF_R|PF_X, not PF_R|PF_W"},
      {"align_not_a_power_of_two", Edited(PT_LOAD, 1, [](auto& p) { p.p_align = 0x1800; }),
       "not a power of two"},
      {"vaddr_offset_incongruent", Edited(PT_LOAD, 1, [](auto& p) { p.p_vaddr += 8; }),
       "differ modulo p_align"},
      {"data_not_writable", Edited(PT_LOAD, 3, [](auto& p) { p.p_flags = PF_R; }),
       "PF_R, not PF_R|PF_W"},
      {"text_not_executable", Edited(PT_LOAD, 1, [](auto& p) { p.p_flags = PF_R; }),
       "with PF_R, not PF_X"},
      {"headers_not_readable", Edited(PT_LOAD, 0, [](auto& p) { p.p_flags = 0; }), "not PF_R"},
      {"dynamic_outside", Edited(PT_DYNAMIC, 0, [](auto& p) { p.p_vaddr = 0x200000; }),
       "lies in no PT_LOAD segment"},
      {"dynamic_moved", Edited(PT_DYNAMIC, 0, [](auto& p) { p.p_vaddr += 8; }),
       "but its PT_LOAD segment maps file offset"},
      {"relro_too_long", Edited(PT_GNU_RELRO, 0, [](auto& p) { p.p_memsz += 0x100000; }),
       "lies in no PT_LOAD segment"},
      {"note_made_dynamic", Edited(PT_NOTE, 0, [](auto& p) { p.p_type = PT_DYNAMIC; }),
       "are both PT_DYNAMIC"},
      {"eh_frame_made_load", Edited(PT_GNU_EH_FRAME, 0, [](auto& p) { p.p_type = PT_LOAD; }),
       "below the end"},
  };
  for (const Case& c : cases) {
    const std::string file = WriteBytes(fmt::format("libgood_{}.so", c.name), c.image);
    const Outcome o = OpenInChild(file);
    EXPECT_EQ(o.kind, Outcome::kRefused) << c.name << ": " << Describe(o);
    EXPECT_EQ(o.message.rfind(file + ": not an Ambidex plugin: not a shared library (truncated "
                                     "or corrupt ELF: ",
                              0),
              0u)
        << c.name << ": " << o.message;
    EXPECT_NE(o.message.find(c.expected), std::string::npos)
        << c.name << ": " << o.message << "\n lacks: " << c.expected;
  }
}

// Every field of every program header set to values around its own and to extremes: the copy
// is refused with an error naming the file, or it opens; dlopen never crashes or hangs.
TEST(ElfSegments, EveryFieldOfEveryProgramHeaderCorruptedNeverCrashes) {
  const Bytes whole = ReadBytes(TestPlugin("good"));
  const std::size_t count = Header(whole).e_phnum;
  ASSERT_GE(count, 5u);
  const auto values = [](std::uint64_t old, std::uint64_t mask) {
    std::vector<std::uint64_t> v = {0,
                                    1,
                                    7,
                                    0x10,
                                    0x1000,
                                    0x200000,
                                    old + 0x1000,
                                    old - 0x1000,
                                    old + 8,
                                    old - 8,
                                    old * 2,
                                    old / 2,
                                    old + 0x100000,
                                    mask,
                                    mask / 2,
                                    old ^ 0x80000000,
                                    0x7fffffff00};
    for (auto& x : v)
      x &= mask;
    return v;
  };
  std::size_t refused = 0, opened = 0, tried = 0;
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t field = 0; field < 8; ++field) {
      // p_type, p_flags (4 bytes each), then six 8-byte fields.
      const std::size_t at = Header(whole).e_phoff + i * sizeof(Elf64_Phdr) +
                             (field < 2 ? 4 * field : 8 * (field - 1));
      const std::size_t width = field < 2 ? 4 : 8;
      std::uint64_t old = 0;
      std::memcpy(&old, whole.data() + at, width);
      const std::uint64_t mask = width == 4 ? 0xffffffffu : ~std::uint64_t{0};
      for (const std::uint64_t value : values(old, mask)) {
        if (value == old) continue;
        Bytes copy = whole;
        std::memcpy(copy.data() + at, &value, width);
        const std::string name = fmt::format("libgood_ph{}_f{}_{:x}.so", i, field, value);
        const std::string file = WriteBytes(name, copy);
        const Outcome o = OpenInChild(file);
        ++tried;
        if (o.kind == Outcome::kOpened) {
          ++opened;
        } else {
          EXPECT_EQ(o.kind, Outcome::kRefused) << name << ": " << Describe(o);
          EXPECT_EQ(o.message.rfind(file + ": ", 0), 0u) << o.message;
          ++refused;
        }
        std::filesystem::remove(file);
      }
    }
  }
  EXPECT_GT(refused, tried / 4);
  EXPECT_GT(opened, 0u);  // e.g. p_paddr, which nothing reads
}

}  // namespace
}  // namespace ambidex::plugin
