#include "sim/block_stack.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <set>

namespace stitchlab::sim {
namespace {

BlockStack Task() { return BlockStack::Create({}).value(); }

TEST(BlockStackTest, DemonstrationsStackTheirOrderAndReplayThroughTheController) {
  const BlockStack task = Task();
  const std::vector<Demonstration> demos = task.Demonstrate(12, 7);
  ASSERT_EQ(demos.size(), 12u);
  for (const Demonstration& demo : demos) {
    EXPECT_TRUE(demo.rollout.survived);
    EXPECT_TRUE(demo.rollout.succeeded);
    EXPECT_EQ(demo.rollout.primitives, demo.described);
    EXPECT_EQ(demo.described.size(), 6u);
    EXPECT_EQ(demo.rollout.executed.length(), task.episode_steps() + 1);
    const Rollout replay = task.Execute(demo.rollout.executed);
    EXPECT_TRUE(replay.succeeded);
    EXPECT_EQ(replay.primitives, demo.described);
  }
}

TEST(BlockStackTest, OrdersAreDistinctPermutationsAndPrimitivesNameColourAndLevel) {
  const std::vector<BlockStack::Order> orders = BlockStack::Orders(100, 3);
  std::set<BlockStack::Order> distinct(orders.begin(), orders.end());
  EXPECT_EQ(distinct.size(), 100u);
  for (const BlockStack::Order& order : orders) {
    EXPECT_EQ(std::set<int>(order.begin(), order.end()), (std::set<int>{0, 1, 2, 3, 4, 5}));
  }
  const std::vector<BlockStack::Order> all = BlockStack::Orders(720, 3);
  EXPECT_EQ(std::set<BlockStack::Order>(all.begin(), all.end()).size(), 720u);
  // The first 100 of 720 are the same orders whatever the count.
  EXPECT_TRUE(std::equal(orders.begin(), orders.end(), all.begin()));
  // Red (0) at the bottom, then blue (2): ids colour * 6 + level.
  EXPECT_EQ(BlockStack::StackPrimitives({0, 2}), (std::vector<int32_t>{0, 13}));
}

TEST(BlockStackTest, ACubeReleasedOffCentreFallsAndIsAtNoLevel) {
  const BlockStack task = Task();
  const double side = task.cube_side();
  // The second cube is released with its centre beyond the first cube's edge.
  const Rollout fallen = task.FollowKeypoints(
      task.StackKeypoints({3, 1}, {{0, 0}, {0.7 * side, 0}}), task.scene().home);
  EXPECT_EQ(fallen.primitives, (std::vector<int32_t>{3 * 6 + 0}));
  EXPECT_FALSE(fallen.succeeded);
  // Released centred, the same two cubes stand.
  const Rollout standing = task.FollowKeypoints(task.StackKeypoints({3, 1}), task.scene().home);
  EXPECT_EQ(standing.primitives, (std::vector<int32_t>{1 * 6 + 1, 3 * 6 + 0}));
}

TEST(BlockStackTest, APlanThatNeverClosesMovesNoCube) {
  const BlockStack task = Task();
  std::vector<Keypoint> keypoints = task.StackKeypoints({0});
  for (Keypoint& k : keypoints) k.target.opening = task.scene().gripper.max_opening;
  const Rollout rollout = task.FollowKeypoints(keypoints, task.scene().home);
  EXPECT_TRUE(rollout.survived);
  EXPECT_TRUE(rollout.primitives.empty());
}

TEST(BlockStackTest, SameSeedSameDemonstrationsOtherSeedOthers) {
  const BlockStack task = Task();
  const std::vector<Demonstration> a = task.Demonstrate(2, 11);
  const std::vector<Demonstration> b = task.Demonstrate(2, 11);
  const std::vector<Demonstration> c = task.Demonstrate(2, 12);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(a[i].rollout.executed.states, b[i].rollout.executed.states);
    EXPECT_EQ(a[i].rollout.primitives, b[i].rollout.primitives);
    EXPECT_NE(a[i].rollout.executed.states, c[i].rollout.executed.states);
  }
}

TEST(BlockStackTest, NonFinitePlansDoNotSurvive) {
  const BlockStack task = Task();
  Trajectory plan;
  plan.state_dim = 4;
  const std::vector<float> start = task.StartState();
  plan.Append(start.data());
  const float bad[4] = {0, std::numeric_limits<float>::quiet_NaN(), 0.1f, 0.08f};
  plan.Append(bad);
  EXPECT_FALSE(task.Execute(plan).survived);
  EXPECT_FALSE(task.Execute(Trajectory{4, {}}).survived);
}

TEST(BlockStackTest, OptionsOutOfRangeNameTheirField) {
  ManipulationOptions options;
  options.episode_steps = -1;
  EXPECT_NE(BlockStack::Create(options).status().message().find("task.episode_steps"),
            std::string::npos);
  options = {};
  options.keypoint_noise = 0.5;
  EXPECT_NE(BlockStack::Create(options).status().message().find("task.keypoint_noise"),
            std::string::npos);
}

}  // namespace
}  // namespace stitchlab::sim
