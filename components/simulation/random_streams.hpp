#pragma once
/// @file
/// Independent, seeded random streams, one per purpose, so that e.g. dropping a command does not
/// shift the encoder noise sequence. Same seed -> same streams -> bit-identical results.
#include <cstdint>
#include <random>

namespace ambidex::simulation {

/// SplitMix64 of (seed, stream): well-mixed seeds for std::mt19937_64.
inline std::uint64_t StreamSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// The purposes that draw random numbers.
enum class RandomStream : std::uint64_t {
  kEncoderOffset = 1,
  kEncoderNoise = 2,
  kForceTorqueNoise = 3,
  kCommandDrop = 4,
};

inline std::mt19937_64 MakeStream(std::uint64_t seed, RandomStream stream) {
  return std::mt19937_64(StreamSeed(seed, static_cast<std::uint64_t>(stream)));
}

}  // namespace ambidex::simulation
