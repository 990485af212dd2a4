#pragma once
/// @file
/// The three check tiers of Ambidex (after Drake's drake_assert.h):
///  - AMBIDEX_ASSERT(cond): a developer check, compiled out with NDEBUG; for invariants on hot
///  paths.
///  - AMBIDEX_DEMAND(cond): always on; aborts with file:line when an internal invariant is broken.
///  - AMBIDEX_THROW_UNLESS(cond, ErrorType, fmt, args...): user input; throws ErrorType with a
///  message
///    that names the bad value and how to fix it.
#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>

#include "framework/common/error.hpp"

#define AMBIDEX_DEMAND(cond)                                                                 \
  do {                                                                                       \
    if (!(cond)) {                                                                           \
      std::fprintf(stderr, "%s:%d: AMBIDEX_DEMAND(%s) failed\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                          \
    }                                                                                        \
  } while (0)

#ifdef NDEBUG
#define AMBIDEX_ASSERT(cond) \
  do {                       \
  } while (0)
#else
#define AMBIDEX_ASSERT(cond) AMBIDEX_DEMAND(cond)
#endif

#define AMBIDEX_THROW_UNLESS(cond, ErrorType, ...)          \
  do {                                                      \
    if (!(cond)) throw ErrorType(fmt::format(__VA_ARGS__)); \
  } while (0)
