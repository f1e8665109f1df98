#pragma once
/// The integer hashes the deterministic simulation is built from: every scene, view, shape
/// variant, surface sample and ray's noise is a function of (seed, names, counters) through
/// these, so that a data set is the same whatever the thread count or order. Changing them
/// changes every data set and drive.

#include <cstdint>
#include <string>

namespace lidar_completion {

/// splitmix64's output function (Steele, Lea and Flood 2014): a bijective mix of all 64 bits.
/// Each caller combines its inputs into z its own way first.
constexpr std::uint64_t splitmix64Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// 64-bit FNV-1a: the offset basis, and one step folding `value` into `h`.
constexpr std::uint64_t kFnv1aOffset = 1469598103934665603ull;
constexpr std::uint64_t fnv1aStep(std::uint64_t h, std::uint64_t value) {
  return (h ^ value) * 1099511628211ull;
}

/// FNV-1a of a string's bytes (mesh ids as seeds).
inline std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = kFnv1aOffset;
  for (unsigned char c : s)
    h = fnv1aStep(h, c);
  return h;
}

}  // namespace lidar_completion
