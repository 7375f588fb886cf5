#include "metrics/metrics.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace stitchlab::metrics {
namespace {

// Builds the set of one trajectory or rollout, prefixing any error with what it was.
absl::StatusOr<PrimitiveSet> BuildSet(const std::vector<int32_t>& ids, int32_t universe_size,
                                      const std::string& what) {
  absl::StatusOr<PrimitiveSet> set = PrimitiveSet::FromIds(ids, universe_size);
  if (!set.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat(what, ": ", std::string(set.status().message())));
  }
  return set;
}

double Fraction(int64_t count, int64_t total) {
  return total == 0 ? 0.0 : static_cast<double>(count) / static_cast<double>(total);
}

// What Summarize remembers about one distinct outcome E.
struct DistinctOutcome {
  bool memorized = false;
  bool equals_training = false;
  bool seen_successful = false;
  bool seen_novel_and_complete = false;
};

}  // namespace

absl::StatusOr<NoveltyScorer> NoveltyScorer::Create(
    const std::vector<std::vector<int32_t>>& training_primitives, int32_t universe_size,
    NoveltyRule rule) {
  if (universe_size < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("universe size must be non-negative, got ", universe_size));
  }
  std::unordered_set<PrimitiveSet, PrimitiveSetHash> seen;
  std::vector<PrimitiveSet> training;
  for (size_t i = 0; i < training_primitives.size(); ++i) {
    absl::StatusOr<PrimitiveSet> set =
        BuildSet(training_primitives[i], universe_size, absl::StrCat("training trajectory ", i));
    if (!set.ok()) return set.status();
    if (seen.insert(*set).second) training.push_back(*std::move(set));
  }
  return NoveltyScorer(std::move(training), universe_size, rule);
}

NoveltyScorer::NoveltyScorer(std::vector<PrimitiveSet> training, int32_t universe_size,
                             NoveltyRule rule)
    : universe_size_(universe_size), rule_(rule), training_(std::move(training)) {
  // Largest first, so a subset search stops at the first set smaller than E.
  std::stable_sort(
      training_.begin(), training_.end(),
      [](const PrimitiveSet& a, const PrimitiveSet& b) { return a.size() > b.size(); });
  training_lookup_.insert(training_.begin(), training_.end());
  if (!training_.empty()) max_training_size_ = training_.front().size();
}

bool NoveltyScorer::EqualsTrainingSet(const PrimitiveSet& outcome) const {
  return training_lookup_.count(outcome) > 0;
}

bool NoveltyScorer::IsMemorized(const PrimitiveSet& outcome) const {
  if (EqualsTrainingSet(outcome)) return true;
  if (rule_ == NoveltyRule::kEquality) return false;
  for (const PrimitiveSet& t : training_) {
    if (t.size() < outcome.size()) break;  // No later T_i is large enough to contain E.
    if (outcome.IsSubsetOf(t)) return true;
  }
  return false;
}

OutcomeScore NoveltyScorer::ScoreSet(const PrimitiveSet& outcome, bool succeeded) const {
  if (outcome.universe_size() != universe_size_) {
    std::fprintf(stderr, "stitchlab: NoveltyScorer over %d primitives scored a set over %d\n",
                 universe_size_, outcome.universe_size());
    std::abort();
  }
  OutcomeScore score;
  score.novel = !IsMemorized(outcome);
  score.complete = succeeded && outcome.size() >= max_training_size_;
  score.novel_and_complete = score.novel && score.complete;
  return score;
}

absl::StatusOr<OutcomeScore> NoveltyScorer::Score(const std::vector<int32_t>& outcome,
                                                  bool succeeded) const {
  absl::StatusOr<PrimitiveSet> set = BuildSet(outcome, universe_size_, "outcome");
  if (!set.ok()) return set.status();
  return ScoreSet(*set, succeeded);
}

absl::StatusOr<NoveltySummary> NoveltyScorer::Summarize(
    const std::vector<std::vector<int32_t>>& outcomes, const std::vector<bool>& succeeded,
    const std::vector<int64_t>& curve_counts) const {
  if (outcomes.size() != succeeded.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat(outcomes.size(), " outcomes but ", succeeded.size(), " success flags"));
  }
  for (size_t i = 0; i < curve_counts.size(); ++i) {
    if (curve_counts[i] < 0) {
      return absl::InvalidArgumentError(
          absl::StrCat("curve count ", i, " is negative: ", curve_counts[i]));
    }
  }
  const int64_t n = static_cast<int64_t>(outcomes.size());
  NoveltySummary summary;
  summary.num_rollouts = n;
  int64_t num_succeeded = 0, num_complete = 0, num_novel = 0, num_novel_and_complete = 0;
  // unique_nc_after[k]: distinct novel-and-complete outcomes among the first k rollouts.
  std::vector<int64_t> unique_nc_after(n + 1, 0);
  std::unordered_map<PrimitiveSet, DistinctOutcome, PrimitiveSetHash> distinct;
  for (int64_t k = 0; k < n; ++k) {
    absl::StatusOr<PrimitiveSet> set =
        BuildSet(outcomes[k], universe_size_, absl::StrCat("rollout ", k));
    if (!set.ok()) return set.status();
    auto [it, inserted] = distinct.try_emplace(*set);
    DistinctOutcome& d = it->second;
    if (inserted) {
      d.memorized = IsMemorized(*set);
      d.equals_training = EqualsTrainingSet(*set);
    }
    const bool success = succeeded[k];
    const bool novel = !d.memorized;
    const bool complete = success && set->size() >= max_training_size_;
    num_succeeded += success;
    num_novel += novel;
    num_complete += complete;
    if (success && !d.seen_successful) {
      d.seen_successful = true;
      ++summary.unique_successful_outcomes;
      summary.unique_successful_novel_by_equality += !d.equals_training;
    }
    if (novel && complete) {
      ++num_novel_and_complete;
      if (!d.seen_novel_and_complete) {
        d.seen_novel_and_complete = true;
        ++summary.unique_novel_and_complete;
      }
    }
    unique_nc_after[k + 1] = summary.unique_novel_and_complete;
  }
  summary.unique_outcomes = static_cast<int64_t>(distinct.size());
  summary.success_rate = Fraction(num_succeeded, n);
  summary.completion_rate = Fraction(num_complete, n);
  summary.novelty_rate = Fraction(num_novel, n);
  summary.novel_and_complete_rate = Fraction(num_novel_and_complete, n);
  for (int64_t count : curve_counts) {
    if (count <= n) summary.curve.push_back({count, unique_nc_after[count]});
  }
  return summary;
}

std::vector<int64_t> LogSpacedCounts(int64_t n) {
  std::vector<int64_t> counts;
  for (int64_t decade = 1;; decade *= 10) {
    for (int64_t multiple : {1, 2, 5}) {
      if (decade <= n / multiple) counts.push_back(decade * multiple);
    }
    if (decade > n / 10) break;  // The next decade exceeds n (and might overflow).
  }
  if (n > 0 && counts.back() != n) counts.push_back(n);
  return counts;
}

absl::StatusOr<double> MeanDistinctSuccessfulPerGroup(
    const std::vector<std::vector<int32_t>>& outcomes, const std::vector<bool>& succeeded,
    const std::vector<int64_t>& groups, int64_t group_count) {
  if (outcomes.size() != succeeded.size() || outcomes.size() != groups.size()) {
    return absl::InvalidArgumentError("outcomes, succeeded and groups must have one entry each");
  }
  if (group_count < 1) return absl::InvalidArgumentError("group_count must be > 0");
  std::vector<std::set<std::vector<int32_t>>> distinct(group_count);
  for (size_t i = 0; i < outcomes.size(); ++i) {
    if (groups[i] < 0 || groups[i] >= group_count) {
      return absl::InvalidArgumentError(
          absl::StrCat("groups[", i, "] = ", groups[i], " is outside [0, ", group_count, ")"));
    }
    if (succeeded[i]) distinct[groups[i]].insert(outcomes[i]);
  }
  double total = 0;
  for (const auto& paths : distinct) total += static_cast<double>(paths.size());
  return total / static_cast<double>(group_count);
}

absl::StatusOr<SeedAggregate> AggregateAcrossSeeds(const std::vector<NoveltySummary>& per_seed) {
  if (per_seed.empty()) {
    return absl::InvalidArgumentError("aggregating across seeds needs at least one summary");
  }
  // Every field is finite, so MeanWithConfidence95 cannot fail once there is a value.
  auto across = [&per_seed](auto field) {
    std::vector<double> values;
    values.reserve(per_seed.size());
    for (const NoveltySummary& s : per_seed) values.push_back(static_cast<double>(s.*field));
    return *MeanWithConfidence95(values);
  };
  SeedAggregate aggregate;
  aggregate.success_rate = across(&NoveltySummary::success_rate);
  aggregate.completion_rate = across(&NoveltySummary::completion_rate);
  aggregate.novelty_rate = across(&NoveltySummary::novelty_rate);
  aggregate.novel_and_complete_rate = across(&NoveltySummary::novel_and_complete_rate);
  aggregate.unique_novel_and_complete = across(&NoveltySummary::unique_novel_and_complete);
  aggregate.unique_outcomes = across(&NoveltySummary::unique_outcomes);
  aggregate.unique_successful_outcomes = across(&NoveltySummary::unique_successful_outcomes);
  aggregate.unique_successful_novel_by_equality =
      across(&NoveltySummary::unique_successful_novel_by_equality);
  return aggregate;
}

}  // namespace stitchlab::metrics
