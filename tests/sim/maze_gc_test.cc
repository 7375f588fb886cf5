#include "sim/maze_gc.h"

#include <set>

#include "gtest/gtest.h"

namespace stitchlab::sim {
namespace {

TEST(MazeGoalConditionedTest, ReleasedDatasetShapeAndEveryWalkSucceeds) {
  auto gc = MazeGoalConditioned::Create(MazeOptions{});
  ASSERT_TRUE(gc.ok());
  EXPECT_EQ(gc->BorderIntersections().size(), 20u);
  const std::vector<GoalWalk> walks = gc->Dataset(/*seed=*/0);
  ASSERT_EQ(walks.size(), 280u);
  std::set<std::vector<int32_t>> paths;
  for (size_t i = 0; i < walks.size(); ++i) {
    const GoalWalk& w = walks[i];
    EXPECT_TRUE(w.rollout.survived && w.rollout.succeeded) << "walk " << i;
    // Starts at its start, ends at its goal.
    const auto [sx, sy] = gc->Position(w.start);
    EXPECT_NEAR(w.rollout.executed.state(0)[0], sx, 1e-6) << i;
    EXPECT_NEAR(w.rollout.executed.state(0)[1], sy, 1e-6) << i;
    const Rollout replay = gc->Execute(w.rollout.executed, w.goal);
    EXPECT_TRUE(replay.succeeded) << "walk " << i;
    paths.insert(w.rollout.primitives);
  }
  // Degenerate corner-to-itself walks and mirrored duplicates make fewer distinct paths.
  EXPECT_LT(paths.size(), 280u);
  EXPECT_GT(paths.size(), 150u);
}

TEST(MazeGoalConditionedTest, EvaluationPairsAreExactlyTheUnconnectedOnes) {
  auto gc = MazeGoalConditioned::Create(MazeOptions{});
  ASSERT_TRUE(gc.ok());
  std::vector<Trajectory> training;
  for (const GoalWalk& w : gc->Dataset(0)) training.push_back(w.rollout.executed);
  const auto pairs = gc->EvaluationPairs(training);
  EXPECT_FALSE(pairs.empty());
  EXPECT_LT(pairs.size(), 60u);
  std::set<std::pair<int, int>> unconnected(pairs.begin(), pairs.end());
  for (int s : gc->BorderIntersections()) {
    for (int g : gc->BorderIntersections()) {
      if (s == g) continue;
      bool connected = false;
      for (const Trajectory& t : training) connected |= gc->Connects(t, s, g);
      EXPECT_EQ(unconnected.count({s, g}) == 1, !connected) << s << " -> " << g;
    }
  }
  // Every corner-to-corner walk direction is in the data, so no corner pair along them remains.
  EXPECT_EQ(unconnected.count({0, 35}), 0u);
  EXPECT_EQ(unconnected.count({35, 0}), 0u);
}

}  // namespace
}  // namespace stitchlab::sim
