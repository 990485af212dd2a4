#pragma once
/// @file
/// How a command declares a numeric option: with the range of values it accepts, so that every
/// numeric option of every command refuses at parse time what it cannot use (exit 2, the message
/// naming the option) instead of running on it: `--duration nan` (a hang), `--timeout-ms inf`,
/// `--realtime-factor 0`, `--domain -1`, `--seed -1` (a wrap to 2^64-1), `--count 1e30`.
///
/// A number is read whole and in decimal: an integer type takes digits with an optional '-'
/// (none for an unsigned type, no base prefix, no overflow); a floating-point type takes the
/// decimal and exponent forms and must be finite. Then it must lie in the option's range.
/// The help shows the range after the type: `--domain INT:[0, 230]`.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

namespace ambidex::tools {

/// The values a numeric option accepts: [min, max], or (min, max] with min_exclusive.
template <class T>
struct NumberRange {
  T min = std::numeric_limits<T>::lowest();
  T max = std::numeric_limits<T>::max();
  bool min_exclusive = false;

  /// "[0, 230]", "(0, 1000000]".
  std::string Describe() const {
    return fmt::format("{}{}, {}]", min_exclusive ? "(" : "[", min, max);
  }
  bool Contains(T v) const { return (min_exclusive ? v > min : v >= min) && v <= max; }
};

/// [min, max].
template <class T>
constexpr NumberRange<T> InRange(T min, T max) {
  return {min, max, false};
}
/// (0, max]: a positive value.
template <class T>
constexpr NumberRange<T> Positive(T max) {
  return {T{0}, max, true};
}

/// Durations in seconds: (0, 1e6] (11.6 days; a longer run goes without a limit).
inline constexpr NumberRange<double> kSeconds = Positive(1e6);
/// Durations in milliseconds: (0, 1e9], the same span.
inline constexpr NumberRange<double> kMilliseconds = Positive(1e9);
/// Simulated seconds per wall second: [0.001, 1e6].
inline constexpr NumberRange<double> kRealtimeFactors = InRange(1e-3, 1e6);
/// Random seeds: any 64-bit unsigned value.
inline constexpr NumberRange<std::uint64_t> kSeeds{};
/// Smoothing cycles and similar work counts: [0, 1e6].
inline constexpr NumberRange<int> kCycles = InRange(0, 1'000'000);
/// TBB threads: [0, 1024] (0: TBB's default).
inline constexpr NumberRange<int> kThreads = InRange(0, 1024);

/// `text` as a T in `range`, or nullopt with the reason in `why`: "'nan' is not a finite
/// number", "'1.5' is not an integer", "-1 is outside [0, 230]".
template <class T>
std::optional<T> ParseNumber(std::string_view text, const NumberRange<T>& range, std::string& why) {
  static_assert(std::is_integral_v<T> != std::is_same_v<T, double> && !std::is_same_v<T, bool>);
  const char* first = text.data();
  const char* last = first + text.size();
  // Integers are read through the 64-bit type of their signedness; a '-' before an unsigned
  // type's digits is read as signed so that "-1" is out of range, not "not an integer".
  using Wide =
      std::conditional_t<std::is_floating_point_v<T>, double,
                         std::conditional_t<std::is_signed_v<T>, std::int64_t, std::uint64_t>>;
  Wide value{};
  std::int64_t negative{};
  std::from_chars_result r{};
  const bool minus_unsigned = std::is_unsigned_v<T> && !text.empty() && text.front() == '-';
  if (minus_unsigned) {
    r = std::from_chars(first, last, negative);
  } else {
    r = std::from_chars(first, last, value);
  }
  if (r.ptr != last || r.ec == std::errc::invalid_argument) {
    why = fmt::format("'{}' is not {}", text,
                      std::is_floating_point_v<T> ? "a number" : "an integer");
    return std::nullopt;
  }
  if constexpr (std::is_floating_point_v<T>) {
    if (r.ec == std::errc() && !std::isfinite(value)) {
      why = fmt::format("'{}' is not a finite number", text);
      return std::nullopt;
    }
  }
  bool fits = r.ec == std::errc() && !minus_unsigned;
  if constexpr (std::is_integral_v<T>) fits = fits && std::in_range<T>(value);
  fits = fits && range.Contains(static_cast<T>(value));
  if (!fits) {
    why = fmt::format("{} is outside {}", text, range.Describe());
    return std::nullopt;
  }
  return static_cast<T>(value);
}

/// Adds option `name` (CLI11 names, e.g. "-n,--count") bound to `value`, accepting only numbers
/// of `range`: anything else fails the parse with "NAME: WHY" (exit 2).
template <class T>
CLI::Option* AddNumber(CLI::App& cmd, const std::string& name, T& value, const std::string& help,
                       const NumberRange<T>& range) {
  CLI::Validator check(
      [range](std::string& text) {
        std::string why;
        const std::optional<T> v = ParseNumber(text, range, why);
        if (!v) return why;
        // CLI11 converts the text itself (integers with base prefixes): give it the value in
        // the one spelling that converts back exactly.
        text = fmt::format("{}", *v);
        return std::string();
      },
      range.Describe());
  return cmd.add_option(name, value, help)->transform(check);
}

}  // namespace ambidex::tools
