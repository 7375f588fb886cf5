#include "metrics/primitive_set.h"

#include <cstdio>
#include <cstdlib>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace stitchlab::metrics {
namespace {

constexpr int32_t kBitsPerWord = 64;

[[noreturn]] void Die(const std::string& message) {
  std::fprintf(stderr, "stitchlab: PrimitiveSet: %s\n", message.c_str());
  std::abort();
}

}  // namespace

PrimitiveSet::PrimitiveSet(int32_t universe_size) : universe_size_(universe_size) {
  if (universe_size < 0) Die(absl::StrCat("negative universe size ", universe_size));
  words_.assign((static_cast<size_t>(universe_size) + kBitsPerWord - 1) / kBitsPerWord, 0);
}

absl::StatusOr<PrimitiveSet> PrimitiveSet::FromIds(const std::vector<int32_t>& ids,
                                                   int32_t universe_size) {
  if (universe_size < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("universe size must be non-negative, got ", universe_size));
  }
  PrimitiveSet set(universe_size);
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] < 0 || ids[i] >= universe_size) {
      return absl::InvalidArgumentError(absl::StrCat("primitive id ", ids[i], " at position ", i,
                                                     " is outside [0, ", universe_size, ")"));
    }
    set.Insert(ids[i]);
  }
  return set;
}

void PrimitiveSet::Insert(int32_t id) {
  if (id < 0 || id >= universe_size_) {
    Die(absl::StrCat("id ", id, " inserted outside [0, ", universe_size_, ")"));
  }
  uint64_t& word = words_[id / kBitsPerWord];
  const uint64_t bit = uint64_t{1} << (id % kBitsPerWord);
  if ((word & bit) == 0) {
    word |= bit;
    ++count_;
  }
}

bool PrimitiveSet::Contains(int32_t id) const {
  if (id < 0 || id >= universe_size_) return false;
  return (words_[id / kBitsPerWord] >> (id % kBitsPerWord)) & 1;
}

bool PrimitiveSet::IsSubsetOf(const PrimitiveSet& other) const {
  if (universe_size_ != other.universe_size_) {
    Die(absl::StrCat("subset test across universes of size ", universe_size_, " and ",
                     other.universe_size_));
  }
  if (count_ > other.count_) return false;
  for (size_t w = 0; w < words_.size(); ++w) {
    if ((words_[w] & ~other.words_[w]) != 0) return false;
  }
  return true;
}

std::vector<int32_t> PrimitiveSet::ToIds() const {
  std::vector<int32_t> ids;
  ids.reserve(count_);
  for (size_t w = 0; w < words_.size(); ++w) {
    for (uint64_t bits = words_[w]; bits != 0; bits &= bits - 1) {
      ids.push_back(static_cast<int32_t>(w) * kBitsPerWord + __builtin_ctzll(bits));
    }
  }
  return ids;
}

size_t PrimitiveSet::Hash() const {
  // FNV-1a over the words, then the universe size; sets are small so this stays cheap.
  uint64_t h = 1469598103934665603ull;
  for (uint64_t word : words_) {
    h = (h ^ word) * 1099511628211ull;
    h ^= h >> 29;
  }
  h = (h ^ static_cast<uint64_t>(universe_size_)) * 1099511628211ull;
  return static_cast<size_t>(h ^ (h >> 32));
}

}  // namespace stitchlab::metrics
