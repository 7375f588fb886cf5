#include "sim/didactic.h"

#include <gtest/gtest.h>

namespace stitchlab::sim {
namespace {

TEST(DidacticTest, TheThreeDemonstrationsDoWhatTheyDescribeAndNoneSolvesTheTest) {
  const Didactic task = Didactic::Create({}).value();
  const std::vector<Demonstration> demos = task.Demonstrate(3, 1);
  ASSERT_EQ(demos.size(), 3u);
  for (const Demonstration& demo : demos) {
    EXPECT_TRUE(demo.rollout.survived);
    EXPECT_FALSE(demo.rollout.succeeded);
    EXPECT_TRUE(demo.rollout.primitives.empty());
  }
  // Demonstration 0 starts above A, demonstration 1 above B, the move goes from A to B.
  const auto start = [&](int i) { return demos[i].rollout.executed.state(0); };
  const auto end = [&](int i) {
    return demos[i].rollout.executed.state(demos[i].rollout.executed.length() - 1);
  };
  EXPECT_NEAR(start(0)[0], task.above_a().x, 1e-6);
  EXPECT_NEAR(start(1)[0], task.above_b().x, 1e-6);
  EXPECT_NEAR(start(2)[0], task.above_a().x, 1e-6);
  EXPECT_NEAR(end(2)[0], task.above_b().x, 1e-3);
}

TEST(DidacticTest, PickingInAAndPlacingInBSucceedsAndReplays) {
  const Didactic task = Didactic::Create({}).value();
  const Rollout composed = task.FollowKeypoints(task.PickInAPlaceInB(), task.above_a());
  EXPECT_TRUE(composed.succeeded);
  EXPECT_TRUE(task.Execute(composed.executed).succeeded);
  // The same plan with the grasp left out moves nothing into B.
  std::vector<Keypoint> empty_handed = task.PickInAPlaceInB();
  for (Keypoint& k : empty_handed) k.target.opening = task.above_a().opening;
  EXPECT_FALSE(task.FollowKeypoints(empty_handed, task.above_a()).succeeded);
}

}  // namespace
}  // namespace stitchlab::sim
