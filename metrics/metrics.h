#pragma once

// Novelty and completeness of rollouts against the training set (section 3.4 of the paper).
// A rollout's outcome is its primitive set E (e.g. the maze intersections it visited); training
// trajectory i has primitive set T_i.

#include <cstdint>
#include <unordered_set>
#include <vector>

#include "absl/status/statusor.h"
#include "metrics/confidence.h"
#include "metrics/primitive_set.h"

namespace stitchlab::metrics {

// When an outcome counts as memorized; every other outcome is novel.
enum class NoveltyRule {
  // The paper's rule and the default: memorized iff E is a subset of some T_i.
  kSubset,
  // The released notebooks' rule: memorized iff E equals some T_i.
  kEquality,
};

// The verdict on one rollout.
struct OutcomeScore {
  bool novel = false;
  // |E| >= |T_i| for every i and the rollout succeeded; a failed rollout is never complete.
  bool complete = false;
  bool novel_and_complete = false;
};

// The number of distinct novel-and-complete outcomes among the first `samples` rollouts.
struct CurvePoint {
  int64_t samples = 0;
  int64_t unique_novel_and_complete = 0;
};

// One model's (one seed's) numbers over a sequence of rollouts. Rates are fractions of all
// rollouts and are 0 when there are none. "Unique" counts distinct sets E.
struct NoveltySummary {
  int64_t num_rollouts = 0;
  double success_rate = 0.0;
  double completion_rate = 0.0;
  // Fraction of rollouts whose E is novel under the scorer's rule, succeeded or not.
  double novelty_rate = 0.0;
  double novel_and_complete_rate = 0.0;
  int64_t unique_novel_and_complete = 0;
  int64_t unique_outcomes = 0;
  int64_t unique_successful_outcomes = 0;
  // The released notebooks' count, whatever the scorer's rule: of the distinct successful
  // outcomes, how many equal no T_i (the paper's "distinct successful paths / novel ones").
  int64_t unique_successful_novel_by_equality = 0;
  // The memorization curve, one point per requested sample count in the order requested.
  std::vector<CurvePoint> curve;
};

// Scores rollouts against a fixed training set. Immutable once created, so one scorer may be
// shared by many threads scoring concurrently; it owns copies of the deduplicated training sets.
//
// With no training trajectories every outcome is novel (no T_i contains or equals it) and
// completeness only requires success (the "for all i" holds vacuously).
//
// Invariants: training_ holds distinct sets sorted by size, largest first; training_lookup_
// holds the same sets; max_training_size_ is the size of the first (0 when there are none).
class NoveltyScorer {
 public:
  // Fails with InvalidArgument if universe_size < 0 or a primitive id of training trajectory i
  // is negative or >= universe_size; the message names i, the id and its position.
  static absl::StatusOr<NoveltyScorer> Create(
      const std::vector<std::vector<int32_t>>& training_primitives, int32_t universe_size,
      NoveltyRule rule = NoveltyRule::kSubset);

  // Scores one outcome; fails with InvalidArgument on an id outside [0, universe_size()).
  absl::StatusOr<OutcomeScore> Score(const std::vector<int32_t>& outcome, bool succeeded) const;
  // As above for a set already built; aborts if its universe size differs from the scorer's.
  OutcomeScore ScoreSet(const PrimitiveSet& outcome, bool succeeded) const;

  // Scores a sequence of rollouts, in order: outcomes[k] with succeeded[k]. `curve_counts` are
  // the sample counts at which to report the memorization curve (prefixes of the sequence);
  // counts above outcomes.size() are omitted from the curve, not clamped. Fails with
  // InvalidArgument if the two vectors differ in length, a curve count is negative, or an id of
  // rollout k is out of range (the message names k).
  absl::StatusOr<NoveltySummary> Summarize(const std::vector<std::vector<int32_t>>& outcomes,
                                           const std::vector<bool>& succeeded,
                                           const std::vector<int64_t>& curve_counts = {}) const;

  NoveltyRule rule() const { return rule_; }
  int32_t universe_size() const { return universe_size_; }
  // Largest |T_i|: the size an outcome needs to be complete.
  int32_t max_training_size() const { return max_training_size_; }
  int64_t num_distinct_training_sets() const { return static_cast<int64_t>(training_.size()); }

  // Whether `outcome` equals some T_i (memorized under the equality rule).
  bool EqualsTrainingSet(const PrimitiveSet& outcome) const;
  // Whether `outcome` is memorized under the scorer's rule.
  bool IsMemorized(const PrimitiveSet& outcome) const;

 private:
  NoveltyScorer(std::vector<PrimitiveSet> training, int32_t universe_size, NoveltyRule rule);

  int32_t universe_size_;
  NoveltyRule rule_;
  std::vector<PrimitiveSet> training_;
  std::unordered_set<PrimitiveSet, PrimitiveSetHash> training_lookup_;
  int32_t max_training_size_ = 0;
};

// Sample counts 1, 2, 5, 10, 20, 50, ... up to n, followed by n itself when it is not already
// the last, so a curve at these counts ends at the full sequence. Empty for n <= 0.
std::vector<int64_t> LogSpacedCounts(int64_t n);

// The paper's Maze-GC count (Table gc_results): outcome i belongs to group groups[i] (an evaluation
// pair); per group, the number of distinct primitive sequences among its successful outcomes;
// their mean over the `group_count` groups (groups with no outcome count as 0). InvalidArgument
// for mismatched lengths or a group outside [0, group_count).
absl::StatusOr<double> MeanDistinctSuccessfulPerGroup(
    const std::vector<std::vector<int32_t>>& outcomes, const std::vector<bool>& succeeded,
    const std::vector<int64_t>& groups, int64_t group_count);

// Each of a NoveltySummary's numbers as a mean and 95% interval across seeds.
struct SeedAggregate {
  MeanInterval success_rate;
  MeanInterval completion_rate;
  MeanInterval novelty_rate;
  MeanInterval novel_and_complete_rate;
  MeanInterval unique_novel_and_complete;
  MeanInterval unique_outcomes;
  MeanInterval unique_successful_outcomes;
  MeanInterval unique_successful_novel_by_equality;
};

// Aggregates one summary per seed; fails with InvalidArgument when there are none.
absl::StatusOr<SeedAggregate> AggregateAcrossSeeds(const std::vector<NoveltySummary>& per_seed);

}  // namespace stitchlab::metrics
