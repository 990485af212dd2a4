#pragma once
/// @file
/// The contract every fuzz target asserts: a parser given any bytes either returns a value that
/// satisfies the target's own checks, or throws the project's error naming the input. Anything
/// else (another exception, a message that does not name the input, a crash) ends the process
/// through Violation(), which libFuzzer and the replay driver (replay_main.cpp) both report as a
/// failure with the input that caused it.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <span>
#include <string>
#include <string_view>

#include "framework/common/error.hpp"

namespace ambidex::fuzz {

/// Prints why the contract broke and aborts.
[[noreturn]] inline void Violation(std::string_view what, std::string_view detail) {
  std::fprintf(stderr, "fuzz contract violated: %.*s\n  %.*s\n", static_cast<int>(what.size()),
               what.data(), static_cast<int>(detail.size()), detail.data());
  std::abort();
}

/// Aborts unless `condition`.
inline void Require(bool condition, std::string_view what, std::string_view detail = {}) {
  if (!condition) Violation(what, detail);
}

/// Whether `message` names `input` followed by a position (":line" with a digit), as
/// "file:line:col: why" or "file:line: why".
inline bool NamesPosition(std::string_view message, std::string_view input) {
  for (std::size_t at = message.find(input); at != std::string_view::npos;
       at = message.find(input, at + 1)) {
    const std::size_t colon = at + input.size();
    if (colon + 1 < message.size() && message[colon] == ':' && message[colon + 1] >= '0' &&
        message[colon + 1] <= '9')
      return true;
  }
  return false;
}

/// Runs `parse`; an ambidex::Error must satisfy `check_error(message)`, anything else thrown is a
/// violation. Returns whether `parse` returned normally.
template <class Parse, class CheckError>
bool Expect(Parse&& parse, CheckError&& check_error) {
  try {
    parse();
    return true;
  } catch (const ambidex::Error& e) {
    check_error(std::string_view(e.what()));
  } catch (const std::exception& e) {
    Violation("an exception that is not an ambidex::Error", e.what());
  } catch (...) {
    Violation("a non-standard exception", "");
  }
  return false;
}

/// The input as text.
inline std::string_view AsText(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace ambidex::fuzz

/// libFuzzer's entry point, defined by each target.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
