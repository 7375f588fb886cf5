#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"

namespace stitchlab::metrics {

// A set of primitive ids drawn from a universe [0, universe_size), stored as a bitset so that
// subset and equality tests are word-wise (an 11x11 maze's 144 intersections fit in 3 words).
// A PrimitiveSet is a value type that owns its words; concurrent const use is safe, mutation
// needs external synchronization.
//
// Invariants:
//   words_.size() == (universe_size_ + 63) / 64;
//   every bit at a position >= universe_size_ is zero;
//   count_ == the number of set bits in words_.
class PrimitiveSet {
 public:
  // An empty set over [0, universe_size). Aborts if universe_size < 0 (a programming error;
  // FromIds validates it for callers passing user input).
  explicit PrimitiveSet(int32_t universe_size);

  // The set of `ids` (duplicates collapse). Fails with InvalidArgument naming the offending id
  // and its position if an id is negative or >= universe_size, or if universe_size < 0.
  static absl::StatusOr<PrimitiveSet> FromIds(const std::vector<int32_t>& ids,
                                              int32_t universe_size);

  // Adds `id`. Aborts if id is outside [0, universe_size()).
  void Insert(int32_t id);

  int32_t universe_size() const { return universe_size_; }
  // Number of primitives in the set (|E|).
  int32_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  bool Contains(int32_t id) const;

  // Whether every primitive of *this is also in `other`. Both sets must share a universe size;
  // a mismatch aborts.
  bool IsSubsetOf(const PrimitiveSet& other) const;

  // The ids in ascending order.
  std::vector<int32_t> ToIds() const;

  size_t Hash() const;

  // Sets over different universes are never equal.
  friend bool operator==(const PrimitiveSet& a, const PrimitiveSet& b) {
    return a.universe_size_ == b.universe_size_ && a.words_ == b.words_;
  }
  friend bool operator!=(const PrimitiveSet& a, const PrimitiveSet& b) { return !(a == b); }

 private:
  int32_t universe_size_;
  int32_t count_ = 0;
  std::vector<uint64_t> words_;
};

// Hasher for unordered containers keyed by PrimitiveSet.
struct PrimitiveSetHash {
  size_t operator()(const PrimitiveSet& set) const { return set.Hash(); }
};

}  // namespace stitchlab::metrics
