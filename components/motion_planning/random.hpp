#pragma once
/// @file
/// The planners' random generator: xoshiro256** (Blackman & Vigna) seeded through splitmix64.
/// It is several times faster than std::mt19937_64, has a 256-bit state that is cheap to copy
/// into a per-thread clone, and is fully specified, so the same seed gives the same path on every
/// platform (std::uniform_real_distribution is not specified bit-exactly; ours is).
#include <cstdint>
#include <limits>

namespace ambidex::planning {

/// A seeded xoshiro256** generator; satisfies std::uniform_random_bit_generator.
class Rng final {
 public:
  using result_type = std::uint64_t;

  /// Seeds the four state words from `seed` with splitmix64 (any seed, including 0, is fine).
  explicit Rng(std::uint64_t seed = 0) { Seed(seed); }

  /// Restarts the sequence from `seed`.
  void Seed(std::uint64_t seed) {
    for (auto& word : s_) {
      seed += 0x9e3779b97f4a7c15ULL;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      word = z ^ (z >> 31);
    }
  }

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  /// The next 64 random bits.
  result_type operator()() {
    const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }

  /// A uniform double in [0, 1) with 53 random bits.
  double Uniform01() { return static_cast<double>((*this)() >> 11) * 0x1.0p-53; }

  /// A uniform double in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }

  /// A uniform integer in [0, n); n must be > 0 (Lemire's multiply-shift, bias below 2^-64 * n).
  std::uint64_t UniformIndex(std::uint64_t n) {
    return static_cast<std::uint64_t>((static_cast<unsigned __int128>((*this)()) * n) >> 64);
  }

  /// True with probability p.
  bool Bernoulli(double p) { return Uniform01() < p; }

 private:
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  std::uint64_t s_[4];
};

}  // namespace ambidex::planning
