#include "metrics/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "metrics/confidence.h"
#include "metrics/primitive_set.h"

namespace stitchlab::metrics {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

using Sets = std::vector<std::vector<int32_t>>;

constexpr int32_t kMaze = 144;  // Intersections of an 11x11 maze.

// Two training paths of four intersections each that share intersection 0.
const Sets kTraining = {{0, 1, 2, 3}, {0, 10, 20, 30}};

NoveltyScorer MakeScorer(const Sets& training, NoveltyRule rule = NoveltyRule::kSubset) {
  absl::StatusOr<NoveltyScorer> scorer = NoveltyScorer::Create(training, kMaze, rule);
  EXPECT_TRUE(scorer.ok()) << scorer.status();
  return *std::move(scorer);
}

OutcomeScore MustScore(const NoveltyScorer& scorer, const std::vector<int32_t>& e, bool ok) {
  absl::StatusOr<OutcomeScore> score = scorer.Score(e, ok);
  EXPECT_TRUE(score.ok()) << score.status();
  return score.value_or(OutcomeScore{});
}

TEST(PrimitiveSetTest, SubsetEqualityAndIds) {
  PrimitiveSet a = *PrimitiveSet::FromIds({130, 3, 64, 3}, kMaze);
  PrimitiveSet b = *PrimitiveSet::FromIds({3, 64, 130, 143, 0}, kMaze);
  EXPECT_EQ(a.size(), 3);
  EXPECT_THAT(a.ToIds(), ElementsAre(3, 64, 130));
  EXPECT_TRUE(a.IsSubsetOf(b));
  EXPECT_FALSE(b.IsSubsetOf(a));
  EXPECT_TRUE(a.IsSubsetOf(a));
  EXPECT_TRUE(PrimitiveSet(kMaze).IsSubsetOf(a));
  EXPECT_EQ(a, *PrimitiveSet::FromIds({64, 130, 3}, kMaze));
  EXPECT_NE(a, b);
  EXPECT_NE(PrimitiveSet(16), PrimitiveSet(144));
  EXPECT_TRUE(b.Contains(143));
  EXPECT_FALSE(b.Contains(144));
}

TEST(PrimitiveSetTest, RejectsIdsOutsideTheUniverse) {
  absl::Status status = PrimitiveSet::FromIds({1, 16}, 16).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("primitive id 16 at position 1"));
  EXPECT_FALSE(PrimitiveSet::FromIds({-1}, 16).ok());
  EXPECT_FALSE(PrimitiveSet::FromIds({}, -1).ok());
}

TEST(NoveltyScorerTest, OutcomeEqualToATrainingSetIsMemorizedAndComplete) {
  NoveltyScorer scorer = MakeScorer(kTraining);
  OutcomeScore score = MustScore(scorer, {3, 2, 1, 0}, true);
  EXPECT_FALSE(score.novel);
  EXPECT_TRUE(score.complete);
  EXPECT_FALSE(score.novel_and_complete);
}

TEST(NoveltyScorerTest, StrictSubsetIsMemorizedAndPartial) {
  OutcomeScore score = MustScore(MakeScorer(kTraining), {0, 1, 2}, true);
  EXPECT_FALSE(score.novel);
  EXPECT_FALSE(score.complete);
}

TEST(NoveltyScorerTest, CombiningTwoTrainingSetsIsNovel) {
  NoveltyScorer scorer = MakeScorer(kTraining);
  OutcomeScore score = MustScore(scorer, {0, 1, 10, 20}, true);
  EXPECT_TRUE(score.novel);
  EXPECT_TRUE(score.complete);
  EXPECT_TRUE(score.novel_and_complete);
  // Novel but too short: partial.
  score = MustScore(scorer, {1, 10}, true);
  EXPECT_TRUE(score.novel);
  EXPECT_FALSE(score.complete);
  EXPECT_FALSE(score.novel_and_complete);
}

TEST(NoveltyScorerTest, FailedRolloutIsNeverComplete) {
  OutcomeScore score = MustScore(MakeScorer(kTraining), {0, 1, 10, 20, 30}, false);
  EXPECT_TRUE(score.novel);
  EXPECT_FALSE(score.complete);
  EXPECT_FALSE(score.novel_and_complete);
}

TEST(NoveltyScorerTest, EqualityRuleCallsAStrictSubsetNovel) {
  const std::vector<int32_t> strict_subset = {0, 1, 2};
  EXPECT_FALSE(MustScore(MakeScorer(kTraining, NoveltyRule::kSubset), strict_subset, true).novel);
  NoveltyScorer equality = MakeScorer(kTraining, NoveltyRule::kEquality);
  EXPECT_TRUE(MustScore(equality, strict_subset, true).novel);
  EXPECT_FALSE(MustScore(equality, {0, 1, 2, 3}, true).novel);
}

TEST(NoveltyScorerTest, CompletenessNeedsTheLargestTrainingSize) {
  NoveltyScorer scorer = MakeScorer({{0, 1}, {5, 6, 7, 8, 9}, {0, 1, 2}});
  EXPECT_EQ(scorer.max_training_size(), 5);
  EXPECT_FALSE(MustScore(scorer, {20, 21, 22, 23}, true).complete);
  EXPECT_TRUE(MustScore(scorer, {20, 21, 22, 23, 24}, true).complete);
  EXPECT_TRUE(MustScore(scorer, {20, 21, 22, 23, 24, 25}, true).complete);
}

TEST(NoveltyScorerTest, DuplicateTrainingSetsAreCollapsed) {
  NoveltyScorer scorer = MakeScorer({{1, 2}, {2, 1}, {2, 1, 1}, {3}});
  EXPECT_EQ(scorer.num_distinct_training_sets(), 2);
}

TEST(NoveltyScorerTest, EmptyTrainingSetMakesEveryOutcomeNovelAndCompleteOnSuccess) {
  NoveltyScorer scorer = MakeScorer({});
  EXPECT_EQ(scorer.max_training_size(), 0);
  OutcomeScore score = MustScore(scorer, {}, true);
  EXPECT_TRUE(score.novel);
  EXPECT_TRUE(score.novel_and_complete);
  score = MustScore(scorer, {4, 5}, false);
  EXPECT_TRUE(score.novel);
  EXPECT_FALSE(score.complete);
}

TEST(NoveltyScorerTest, InvalidIdsAreRejectedWithTheIndexNamed) {
  absl::Status status = NoveltyScorer::Create({{0, 1}, {2, 3}, {4, 144}}, kMaze).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("training trajectory 2"));
  EXPECT_THAT(status.message(), HasSubstr("primitive id 144"));

  NoveltyScorer scorer = MakeScorer(kTraining);
  status = scorer.Summarize({{0}, {1}, {2, -3}}, {true, true, true}).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("rollout 2"));
  EXPECT_THAT(status.message(), HasSubstr("primitive id -3"));
  EXPECT_EQ(scorer.Score({-1}, true).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(scorer.Summarize({{0}}, {true, false}).ok());
  EXPECT_FALSE(scorer.Summarize({{0}}, {true}, {-1}).ok());
  EXPECT_FALSE(NoveltyScorer::Create({}, -5).ok());
}

TEST(NoveltyScorerTest, SummaryCountsDuplicatesOnce) {
  NoveltyScorer scorer = MakeScorer(kTraining);
  const Sets outcomes = {
      {0, 1, 10, 20},      // novel, complete
      {20, 10, 1, 0},      // the same set again
      {0, 1, 2, 3},        // memorized, complete
      {0, 1, 10, 20, 30},  // novel, failed
      {0, 1, 10, 20, 30},  // the same set, succeeded: novel and complete
      {1, 2},              // memorized, partial
  };
  NoveltySummary s = *scorer.Summarize(outcomes, {true, true, true, false, true, true});
  EXPECT_EQ(s.num_rollouts, 6);
  EXPECT_DOUBLE_EQ(s.success_rate, 5.0 / 6);
  EXPECT_DOUBLE_EQ(s.completion_rate, 4.0 / 6);
  EXPECT_DOUBLE_EQ(s.novelty_rate, 4.0 / 6);
  EXPECT_DOUBLE_EQ(s.novel_and_complete_rate, 3.0 / 6);
  EXPECT_EQ(s.unique_novel_and_complete, 2);
  EXPECT_EQ(s.unique_outcomes, 4);
  EXPECT_EQ(s.unique_successful_outcomes, 4);
  // Of the successful sets only {0, 1, 2, 3} equals a training set.
  EXPECT_EQ(s.unique_successful_novel_by_equality, 3);
  EXPECT_TRUE(s.curve.empty());
}

TEST(NoveltyScorerTest, EmptySummaryIsAllZero) {
  NoveltySummary s = *MakeScorer(kTraining).Summarize({}, {}, {0, 1});
  EXPECT_EQ(s.num_rollouts, 0);
  EXPECT_EQ(s.completion_rate, 0.0);
  EXPECT_EQ(s.unique_outcomes, 0);
  ASSERT_EQ(s.curve.size(), 1u);
  EXPECT_EQ(s.curve[0].samples, 0);
}

TEST(NoveltyScorerTest, MemorizationCurveFollowsPrefixesAndOmitsCountsBeyondTheEnd) {
  NoveltyScorer scorer = MakeScorer(kTraining);
  const std::vector<int32_t> a = {0, 1, 10, 20}, b = {0, 2, 10, 30}, c = {3, 2, 1, 0};
  // Rollouts: a, a, c (memorized), b, a, b(failed), then a new one.
  const Sets outcomes = {a, a, c, b, a, b, {5, 6, 7, 8}};
  const std::vector<bool> ok = {true, true, true, true, true, false, true};
  NoveltySummary s = *scorer.Summarize(outcomes, ok, {1, 3, 4, 6, 7, 8, 100, 2});
  using Point = std::pair<int64_t, int64_t>;
  std::vector<Point> curve;
  for (const CurvePoint& p : s.curve) curve.emplace_back(p.samples, p.unique_novel_and_complete);
  EXPECT_THAT(curve, ElementsAre(Point{1, 1}, Point{3, 1}, Point{4, 2}, Point{6, 2}, Point{7, 3},
                                 Point{2, 1}));
  EXPECT_EQ(s.unique_novel_and_complete, 3);
}

TEST(LogSpacedCountsTest, OneTwoFivePerDecadeEndingAtN) {
  EXPECT_THAT(LogSpacedCounts(0), ElementsAre());
  EXPECT_THAT(LogSpacedCounts(1), ElementsAre(1));
  EXPECT_THAT(LogSpacedCounts(5), ElementsAre(1, 2, 5));
  EXPECT_THAT(LogSpacedCounts(7), ElementsAre(1, 2, 5, 7));
  EXPECT_THAT(LogSpacedCounts(100), ElementsAre(1, 2, 5, 10, 20, 50, 100));
  EXPECT_THAT(LogSpacedCounts(1234), ElementsAre(1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 1234));
  EXPECT_EQ(LogSpacedCounts(INT64_MAX).back(), INT64_MAX);
}

TEST(ConfidenceTest, StudentIntervalMatchesHandComputation) {
  // mean 0.9, sd 0.1, t(0.975, 2) = 4.303: half-width 4.303 * 0.1 / sqrt(3) = 0.2484.
  MeanInterval ci = *MeanWithConfidence95({0.8, 0.9, 1.0});
  EXPECT_NEAR(ci.mean, 0.9, 1e-12);
  EXPECT_NEAR(ci.half_width, 0.2484, 1e-4);
  EXPECT_EQ(ci.n, 3);
  // {2, 4}: mean 3, sd sqrt(2), t(0.975, 1) = 12.706: half-width 12.706.
  EXPECT_NEAR(MeanWithConfidence95({2, 4})->half_width, 12.7062, 1e-4);
  MeanInterval one = *MeanWithConfidence95({0.7});
  EXPECT_EQ(one.mean, 0.7);
  EXPECT_EQ(one.half_width, 0.0);
  EXPECT_FALSE(MeanWithConfidence95({}).ok());
  EXPECT_THAT(MeanWithConfidence95({1.0, NAN}).status().message(), HasSubstr("value 1"));
}

TEST(ConfidenceTest, TTable) {
  EXPECT_DOUBLE_EQ(StudentT975(1), 12.7062);
  EXPECT_DOUBLE_EQ(StudentT975(2), 4.3027);
  EXPECT_DOUBLE_EQ(StudentT975(30), 2.0423);
  EXPECT_DOUBLE_EQ(StudentT975(31), 1.96);
  EXPECT_DOUBLE_EQ(StudentT975(1000), 1.96);
}

TEST(ConfidenceTest, AggregatesSummariesAcrossSeeds) {
  std::vector<NoveltySummary> seeds(3);
  seeds[0].completion_rate = 0.8;
  seeds[1].completion_rate = 0.9;
  seeds[2].completion_rate = 1.0;
  seeds[0].unique_novel_and_complete = 4;
  seeds[1].unique_novel_and_complete = 4;
  seeds[2].unique_novel_and_complete = 4;
  SeedAggregate aggregate = *AggregateAcrossSeeds(seeds);
  EXPECT_NEAR(aggregate.completion_rate.mean, 0.9, 1e-12);
  EXPECT_NEAR(aggregate.completion_rate.half_width, 0.2484, 1e-4);
  EXPECT_EQ(aggregate.unique_novel_and_complete.mean, 4.0);
  EXPECT_EQ(aggregate.unique_novel_and_complete.half_width, 0.0);
  EXPECT_FALSE(AggregateAcrossSeeds({}).ok());
}

// The reference definitions of section 3.4, on sorted id vectors.
bool NaiveNovel(const std::vector<int32_t>& e, const Sets& training, NoveltyRule rule) {
  for (const std::vector<int32_t>& t : training) {
    const bool memorized = rule == NoveltyRule::kEquality
                               ? e == t
                               : std::includes(t.begin(), t.end(), e.begin(), e.end());
    if (memorized) return false;
  }
  return true;
}

std::vector<int32_t> RandomSet(std::mt19937& rng, int size) {
  std::set<int32_t> ids;
  std::uniform_int_distribution<int32_t> id(0, kMaze - 1);
  while (static_cast<int>(ids.size()) < size) ids.insert(id(rng));
  return {ids.begin(), ids.end()};
}

TEST(NoveltyScorerTest, LargeRandomRunAgreesWithNaiveReference) {
  std::mt19937 rng(20240611);
  Sets training;
  for (int i = 0; i < 1000; ++i) training.push_back(RandomSet(rng, 12 + i % 7));
  Sets outcomes;
  std::vector<bool> ok;
  std::bernoulli_distribution success(0.7);
  std::uniform_int_distribution<int> size(0, 20);
  for (int k = 0; k < 10000; ++k) {
    if (k % 10 == 0) {  // Some memorized outcomes: a training set or a piece of one.
      std::vector<int32_t> t = training[rng() % training.size()];
      t.resize(t.size() - rng() % 3);
      outcomes.push_back(t);
    } else {
      outcomes.push_back(RandomSet(rng, size(rng)));
    }
    ok.push_back(success(rng));
  }
  int max_size = 0;
  for (const auto& t : training) max_size = std::max<int>(max_size, t.size());
  for (NoveltyRule rule : {NoveltyRule::kSubset, NoveltyRule::kEquality}) {
    NoveltyScorer scorer = MakeScorer(training, rule);
    NoveltySummary s = *scorer.Summarize(outcomes, ok, LogSpacedCounts(outcomes.size()));
    EXPECT_EQ(s.curve.back().samples, 10000);
    int64_t novel = 0;
    std::set<std::vector<int32_t>> naive_unique_nc;  // Over the first 500 rollouts.
    for (int k = 0; k < 10000; ++k) {
      const OutcomeScore score = MustScore(scorer, outcomes[k], ok[k]);
      novel += score.novel;
      // The naive reference checks the first 500 rollouts and every twentieth after them.
      if (k >= 500 && k % 20 != 0) continue;
      const bool naive_novel = NaiveNovel(outcomes[k], training, rule);
      const bool naive_complete = ok[k] && static_cast<int>(outcomes[k].size()) >= max_size;
      ASSERT_EQ(score.novel, naive_novel) << "rollout " << k;
      ASSERT_EQ(score.complete, naive_complete) << "rollout " << k;
      ASSERT_EQ(score.novel_and_complete, naive_novel && naive_complete) << "rollout " << k;
      if (k < 500 && naive_novel && naive_complete) naive_unique_nc.insert(outcomes[k]);
    }
    const auto at_500 = std::find_if(s.curve.begin(), s.curve.end(),
                                     [](const CurvePoint& p) { return p.samples == 500; });
    ASSERT_NE(at_500, s.curve.end());
    EXPECT_EQ(at_500->unique_novel_and_complete, static_cast<int64_t>(naive_unique_nc.size()));
    EXPECT_GT(naive_unique_nc.size(), 0u);
    EXPECT_DOUBLE_EQ(s.novelty_rate, novel / 10000.0);
    EXPECT_GT(novel, 0);
    EXPECT_LT(novel, 10000);
  }
}

// The paper's Maze-GC "unique paths": per pair, distinct successful paths among its own
// rollouts; the same path found from two pairs counts in each, failures and repeats in none.
TEST(PerPairCountTest, DistinctSuccessfulPathsAreCountedPerPairAndAveraged) {
  const std::vector<std::vector<int32_t>> outcomes = {{1, 2}, {1, 2}, {3}, {1, 2}, {4}, {5}};
  const std::vector<bool> succeeded = {true, true, true, true, false, true};
  const std::vector<int64_t> pairs = {0, 0, 0, 1, 1, 1};
  // Pair 0: {1,2} and {3}; pair 1: {1,2} and {5} ({4} failed); pair 2: no rollouts.
  EXPECT_DOUBLE_EQ(*MeanDistinctSuccessfulPerGroup(outcomes, succeeded, pairs, 3), 4.0 / 3);
  EXPECT_DOUBLE_EQ(*MeanDistinctSuccessfulPerGroup(outcomes, succeeded, pairs, 2), 2.0);
  EXPECT_FALSE(MeanDistinctSuccessfulPerGroup(outcomes, succeeded, pairs, 1).ok());
  EXPECT_FALSE(MeanDistinctSuccessfulPerGroup(outcomes, {true}, pairs, 2).ok());
}

}  // namespace
}  // namespace stitchlab::metrics
