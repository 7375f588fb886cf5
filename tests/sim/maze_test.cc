#include "sim/maze.h"

#include <set>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace stitchlab::sim {
namespace {

Maze MakeMaze(int size) {
  MazeOptions options;
  options.size = size;
  auto maze = Maze::Create(options);
  EXPECT_TRUE(maze.ok()) << maze.status();
  return *std::move(maze);
}

TEST(MazeTest, GeometryMatchesTheReleasedMaze) {
  Maze maze = MakeMaze(5);
  const std::vector<double> expected = {-0.96, -0.576, -0.192, 0.192, 0.576, 0.96};
  for (int k = 0; k <= 5; ++k) EXPECT_NEAR(maze.Coordinate(k), expected[k], 1e-12) << k;
  EXPECT_DOUBLE_EQ(maze.block_side(), 0.24);
  ASSERT_EQ(maze.blocks().size(), 25u);
  // The top-left block spans [−0.92, −0.68]: border corridor 0.08, interior corridors 0.16.
  EXPECT_NEAR(maze.blocks()[0].first - 0.12, -0.92, 1e-12);
  EXPECT_NEAR(maze.blocks()[1].first - 0.12 - (maze.blocks()[0].first + 0.12), 0.16, 1e-12);
  EXPECT_EQ(maze.episode_steps(), 500);
  EXPECT_EQ(MakeMaze(11).episode_steps(), 1000);
  // Every intersection lies in a corridor.
  for (int r = 0; r <= 5; ++r) {
    for (int c = 0; c <= 5; ++c) {
      EXPECT_FALSE(maze.InsideBlock(maze.IntersectionX(c), maze.IntersectionY(r)));
    }
  }
  EXPECT_FALSE(Maze::Create(MazeOptions{.size = 1}).ok());
}

TEST(MazeTest, MonotonePathCountsAreBinomial) {
  EXPECT_EQ(MakeMaze(2).CountMonotonePaths(), 6);        // C(4, 2)
  EXPECT_EQ(MakeMaze(5).CountMonotonePaths(), 252);      // C(10, 5)
  EXPECT_EQ(MakeMaze(11).CountMonotonePaths(), 705432);  // C(22, 11)
}

TEST(MazeTest, DemonstrationsSucceedThroughExecuteWithTheirRoutesPrimitives) {
  for (int size : {5, 11}) {
    Maze maze = MakeMaze(size);
    const std::vector<Rollout> demos = maze.Demonstrate(20, /*seed=*/3);
    ASSERT_EQ(demos.size(), 20u);
    for (int i = 0; i < 20; ++i) {
      const Rollout& demo = demos[i];
      EXPECT_TRUE(demo.survived && demo.succeeded) << "size " << size << " demo " << i;
      EXPECT_EQ(demo.executed.length(), maze.episode_steps() + 1);
      const std::vector<int32_t> route = maze.PathPrimitives(maze.DemonstrationRoute(3, i));
      EXPECT_EQ(route.size(), static_cast<size_t>(2 * size + 1));
      EXPECT_EQ(demo.primitives, route) << "size " << size << " demo " << i;
      // Following the demonstration as a plan reproduces it.
      const Rollout replay = maze.Execute(demo.executed);
      EXPECT_TRUE(replay.survived && replay.succeeded);
      EXPECT_EQ(replay.primitives, route);
    }
  }
}

TEST(MazeTest, SameSeedSameBytesOtherSeedOtherRoutes) {
  Maze maze = MakeMaze(5);
  const auto a = maze.Demonstrate(5, 11), b = maze.Demonstrate(5, 11), c = maze.Demonstrate(5, 12);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(a[i].executed.states, b[i].executed.states);
  // Demonstration i does not depend on how many were asked for.
  EXPECT_EQ(maze.Demonstrate(2, 11)[1].executed.states, a[1].executed.states);
  std::set<std::vector<int32_t>> routes_a, routes_c;
  for (int i = 0; i < 5; ++i) {
    routes_a.insert(a[i].primitives);
    routes_c.insert(c[i].primitives);
  }
  EXPECT_NE(routes_a, routes_c);
}

TEST(MazeTest, FiftyDemonstrationsCoverAboutFortyPathsAsReleased) {
  // Released: about 42 distinct paths of the 252 appear among 50 demonstrations.
  Maze maze = MakeMaze(5);
  std::set<std::vector<int32_t>> paths;
  for (const Rollout& demo : maze.Demonstrate(50, /*seed=*/0)) paths.insert(demo.primitives);
  EXPECT_GE(paths.size(), 38u);
  EXPECT_LE(paths.size(), 48u);
}

TEST(MazeTest, PlanCuttingTheCornerKillsTheAgent) {
  Maze maze = MakeMaze(5);
  // Straight diagonal from start to goal: through the blocks.
  Trajectory plan{2, {}};
  for (int t = 0; t <= 500; ++t) {
    const float s = static_cast<float>(-0.96 + 1.92 * t / 500.0);
    const float state[2] = {s, -s};
    plan.Append(state);
  }
  const Rollout rollout = maze.Execute(plan);
  EXPECT_FALSE(rollout.survived);
  EXPECT_FALSE(rollout.succeeded);
  // Frozen where it died: inside the first block it crossed.
  const float* last = rollout.executed.state(rollout.executed.length() - 1);
  EXPECT_TRUE(maze.InsideBlock(last[0], last[1]));
  // Killed on the 10th step of the run inside that began at fatal_entry_step: it moved up to
  // that step and not after.
  const int entry = rollout.fatal_entry_step, died = entry + 10 - 1;
  ASSERT_GT(entry, 0);
  ASSERT_LT(died, rollout.executed.length());
  const auto moved = [&](int k) {
    return rollout.executed.state(k)[0] != rollout.executed.state(k - 1)[0];
  };
  EXPECT_TRUE(moved(died));
  for (int k = died + 1; k < rollout.executed.length(); ++k) ASSERT_FALSE(moved(k)) << k;
}

TEST(MazeTest, BriefClippingIsToleratedUnlessStrict) {
  // Along the top corridor, dipping 0.06 into the first block row for 5 steps, then back.
  auto plan_with_dip = [](int dip_steps) {
    Trajectory plan{2, {}};
    double x = -0.96;
    for (int t = 0; t <= 300; ++t) {
      const bool dip = t >= 30 && t < 30 + dip_steps;
      const float state[2] = {static_cast<float>(x), static_cast<float>(dip ? 0.86 : 0.96)};
      plan.Append(state);
      x = std::min(0.96, x + 0.0064);
    }
    return plan;
  };
  MazeOptions options;
  Maze lenient = *Maze::Create(options);
  options.strict_collision = true;
  Maze strict = *Maze::Create(options);
  EXPECT_TRUE(lenient.Execute(plan_with_dip(5)).survived);
  EXPECT_EQ(lenient.Execute(plan_with_dip(5)).fatal_entry_step, -1);
  const Rollout dipped = lenient.Execute(plan_with_dip(40));
  EXPECT_FALSE(dipped.survived);
  // The dip starts at plan step 30; the agent, capped at max_step, enters a little later.
  EXPECT_GE(dipped.fatal_entry_step, 30);
  EXPECT_LE(dipped.fatal_entry_step, 40);
  EXPECT_FALSE(strict.Execute(plan_with_dip(5)).survived);
}

}  // namespace
}  // namespace stitchlab::sim
