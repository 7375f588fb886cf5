#pragma once

#include <cstdint>

namespace stitchlab::sim {

// A per-item seed (SplitMix64 of seed and index), so item i of a seeded list is the same
// whatever the list's length.
inline uint64_t SplitMix(uint64_t seed, uint64_t index) {
  uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (index + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace stitchlab::sim
