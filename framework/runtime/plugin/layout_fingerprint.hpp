#pragma once
/// @file
/// The constexpr hash behind the plugin layout fingerprints (abi_layout.hpp for the component
/// descriptor, plugins/planners/planner.hpp for the planner table). A fingerprint is FNV-1a (64
/// bit) over the item count and a list of pairs of numbers: (sizeof, alignof) of a type,
/// (offsetof, sizeof) of a member, or (tag, value) of a compiler / standard-library macro. It is
/// computed at compile time on both sides of the boundary, by the plugin (stored in its
/// descriptor) and by the loader (compared), so a layout that changed without a version bump is
/// still caught. Order matters: the same items in another order give another fingerprint.
/// No dependencies: it is tested on its own (tests/unit/graph/plugin_test.cpp).
#include <cstddef>
#include <cstdint>
#include <span>

namespace ambidex::plugin {

/// One pair of numbers of a layout: (size, align), (offset, size) or (tag, value).
struct LayoutItem {
  std::uint64_t first = 0;
  std::uint64_t second = 0;
  friend constexpr bool operator==(const LayoutItem&, const LayoutItem&) = default;
};

/// (sizeof(T), alignof(T)).
template <class T>
constexpr LayoutItem SizeAlign() {
  return LayoutItem{sizeof(T), alignof(T)};
}

/// FNV-1a 64, starting from `seed`, over the number of items, then each item's two numbers (8
/// little-endian bytes each).
constexpr std::uint64_t FingerprintLayout(std::span<const LayoutItem> items,
                                          std::uint64_t seed = 14695981039346656037ull) {
  std::uint64_t hash = seed;
  const auto mix = [&hash](std::uint64_t value) {
    for (int byte = 0; byte < 8; ++byte) {
      hash ^= (value >> (8 * byte)) & 0xffu;
      hash *= 1099511628211ull;
    }
  };
  mix(items.size());
  for (const LayoutItem& item : items) {
    mix(item.first);
    mix(item.second);
  }
  return hash;
}

/// The compiler / standard-library ABI macros, as (tag, value) items: libstdc++'s release date
/// and dual-ABI switch, libc++'s version and ABI version, the debug-mode containers (which change
/// container layouts), the sizes of a pointer and of long. Not the compiler's own version: GCC
/// and Clang builds against one libstdc++ interoperate.
inline constexpr LayoutItem kToolchainLayout[] = {
#if defined(__GLIBCXX__)
    {1, __GLIBCXX__},
    {2, _GLIBCXX_USE_CXX11_ABI},
#else
    {1, 0},
    {2, 0},
#endif
#if defined(_LIBCPP_VERSION)
    {3, _LIBCPP_VERSION},
    {4, _LIBCPP_ABI_VERSION},
#else
    {3, 0},
    {4, 0},
#endif
#if defined(_GLIBCXX_DEBUG) || defined(_LIBCPP_DEBUG)
    {5, 1},
#else
    {5, 0},
#endif
    {6, sizeof(void*)},
    {7, sizeof(long)},
};

/// FingerprintLayout(items) seeded with the toolchain items: what the descriptors carry.
constexpr std::uint64_t FingerprintWithToolchain(std::span<const LayoutItem> items) {
  return FingerprintLayout(items, FingerprintLayout(kToolchainLayout));
}

}  // namespace ambidex::plugin

/// (offsetof(T, member), sizeof(T::member)) as a LayoutItem; T must be standard-layout (the C
/// descriptor structs), else offsetof is not portable (and -Winvalid-offsetof fails the build).
#define AMBIDEX_LAYOUT_MEMBER(T, member)   \
  ::ambidex::plugin::LayoutItem {          \
    offsetof(T, member), sizeof(T::member) \
  }
