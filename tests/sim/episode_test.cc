#include "sim/episode.h"

#include <gtest/gtest.h>

#include <memory>

#include "sim/block_stack.h"
#include "sim/maze.h"

namespace stitchlab::sim {
namespace {

// The plan's states from control step `from` on: what a closed-loop planner hands the episode
// when its new plan starts at the present.
Trajectory From(const Trajectory& plan, int from) {
  Trajectory rest;
  rest.state_dim = plan.state_dim;
  rest.states.assign(plan.states.begin() + static_cast<size_t>(from) * plan.state_dim,
                     plan.states.end());
  return rest;
}

// Follows `plan` in pieces of `piece` control steps, each piece starting at the present.
Rollout InPieces(Episode& episode, const Trajectory& plan, int piece) {
  while (episode.steps_left() > 0) {
    const int at = episode.steps_taken();
    episode.Follow(From(plan, std::min(at, plan.length() - 1)), piece);
  }
  return episode.Finish();
}

void ExpectSameRollout(const Rollout& a, const Rollout& b) {
  EXPECT_EQ(a.executed.states, b.executed.states);  // bit for bit.
  EXPECT_EQ(a.survived, b.survived);
  EXPECT_EQ(a.succeeded, b.succeeded);
  EXPECT_EQ(a.primitives, b.primitives);
  EXPECT_EQ(a.final_cubes, b.final_cubes);
}

TEST(EpisodeTest, AMazePlanFollowedInPiecesIsTheRolloutOfExecutingItWhole) {
  const Maze maze = Maze::Create({}).value();
  for (const Rollout& demo : maze.Demonstrate(4, 11)) {
    const Rollout whole = maze.Execute(demo.executed);
    ASSERT_TRUE(whole.succeeded);
    for (int piece : {1, 37, 120}) {
      std::unique_ptr<Episode> episode =
          maze.Begin({demo.executed.state(0)[0], demo.executed.state(0)[1]}, maze.Goal());
      const Rollout pieces = InPieces(*episode, demo.executed, piece);
      EXPECT_EQ(pieces.executed.length(), maze.episode_steps() + 1);
      ExpectSameRollout(pieces, whole);
    }
  }
}

TEST(EpisodeTest, ABlockStackPlanFollowedInPiecesIsTheRolloutOfExecutingItWhole) {
  const BlockStack task = BlockStack::Create({}).value();
  const Demonstration demo = task.DemonstrationAt(3, 5);
  const Rollout whole = task.Execute(demo.rollout.executed);
  ASSERT_TRUE(whole.succeeded);
  const float* s = demo.rollout.executed.state(0);
  std::unique_ptr<Episode> episode = task.Begin({s[0], s[1], s[2], s[3]});
  EXPECT_EQ(episode->State(), std::vector<float>(s, s + 4));
  const Rollout pieces = InPieces(*episode, demo.rollout.executed, 128);
  ExpectSameRollout(pieces, whole);
  EXPECT_EQ(pieces.primitives, demo.described);
}

TEST(EpisodeTest, TheStateIsTheMeasuredOneAndStepsStopAtTheEpisodesEnd) {
  const Maze maze = Maze::Create({}).value();
  const std::pair<double, double> start = {maze.IntersectionX(0), maze.IntersectionY(0)};
  std::unique_ptr<Episode> episode = maze.Begin(start, maze.Goal());
  // A target far to the right: the agent moves max_step per step along the top corridor.
  const Trajectory east{2,
                        {static_cast<float>(start.first), static_cast<float>(start.second),
                         static_cast<float>(start.first + 1), static_cast<float>(start.second)}};
  episode->Follow(east, 10);
  EXPECT_EQ(episode->steps_taken(), 10);
  EXPECT_NEAR(episode->State()[0], start.first + 10 * maze.options().max_step, 1e-5);
  EXPECT_NEAR(episode->State()[1], start.second, 1e-6);
  episode->Follow(east, maze.episode_steps() * 2);
  EXPECT_EQ(episode->steps_left(), 0);
  const Rollout rollout = episode->Finish();
  EXPECT_EQ(rollout.executed.length(), maze.episode_steps() + 1);
  EXPECT_FALSE(rollout.succeeded);
}

TEST(EpisodeTest, AnUnusablePieceEndsTheAgentsLifeAsAnUnusablePlanDoes) {
  const Maze maze = Maze::Create({}).value();
  const Rollout demo = maze.Demonstrate(1, 2).front();
  std::unique_ptr<Episode> episode =
      maze.Begin({demo.executed.state(0)[0], demo.executed.state(0)[1]}, maze.Goal());
  episode->Follow(demo.executed, 100);
  const std::vector<float> at = episode->State();
  episode->Follow(Trajectory{2, {}}, 1);
  episode->Follow(From(demo.executed, 101), maze.episode_steps());
  EXPECT_EQ(episode->State(), at);  // a dead agent stays where it died.
  const Rollout rollout = episode->Finish();
  EXPECT_FALSE(rollout.survived);
  EXPECT_FALSE(rollout.succeeded);
  EXPECT_FALSE(maze.Execute(Trajectory{2, {}}).survived);
}

}  // namespace
}  // namespace stitchlab::sim
