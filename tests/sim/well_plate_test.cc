#include "sim/well_plate.h"

#include <gtest/gtest.h>

#include <set>

namespace stitchlab::sim {
namespace {

TEST(WellPlateTest, DescriptionsCover76PairsWithoutCollisions) {
  const std::vector<WellPlate::Description> descriptions = WellPlate::Descriptions(50, 5);
  ASSERT_EQ(descriptions.size(), 50u);
  std::set<WellPlate::Move> seen;
  for (const WellPlate::Description& d : descriptions) {
    std::set<int> starts, goals;
    for (const WellPlate::Move& m : d) {
      starts.insert(m.first);
      goals.insert(m.second);
      seen.insert(m);
    }
    EXPECT_EQ(starts.size(), 3u);
    EXPECT_EQ(goals.size(), 3u);
  }
  EXPECT_EQ(seen.size(), 76u);  // the 76 drawn pairs, each in some description; 5 never.
  EXPECT_EQ(WellPlate::Descriptions(50, 5), descriptions);
  EXPECT_NE(WellPlate::Descriptions(50, 6), descriptions);
}

TEST(WellPlateTest, DemonstrationsMoveTheirBlocksAndReplayThroughTheController) {
  const WellPlate task = WellPlate::Create({}).value();
  const std::vector<Demonstration> demos = task.Demonstrate(8, 5);
  for (const Demonstration& demo : demos) {
    EXPECT_EQ(demo.described.size(), 6u);
    EXPECT_TRUE(demo.rollout.succeeded);
    EXPECT_EQ(demo.rollout.primitives, demo.described);
    const Rollout replay = task.Execute(demo.rollout.executed);
    EXPECT_TRUE(replay.succeeded);
    EXPECT_EQ(replay.primitives, demo.described);
  }
}

TEST(WellPlateTest, PrimitivesAreEmptiedStartAndFilledGoalCells) {
  const WellPlate task = WellPlate::Create({}).value();
  EXPECT_EQ(WellPlate::DescribedPrimitives({{4, 0}}), (std::vector<int32_t>{4, 9}));
  // One block moved: its start cell empty, its goal cell full, nothing else.
  const Rollout one = task.FollowKeypoints(task.MoveKeypoints({{4, 8}}), task.scene().home);
  EXPECT_EQ(one.primitives, (std::vector<int32_t>{4, 17}));
  EXPECT_FALSE(one.succeeded);
  // Set down midway between two goal cells, a block fills neither.
  std::vector<Keypoint> keypoints = task.MoveKeypoints({{0, 0}});
  for (size_t i = 4; i < keypoints.size(); ++i) keypoints[i].target.x += 0.03;
  const Rollout between = task.FollowKeypoints(keypoints, task.scene().home);
  EXPECT_EQ(between.primitives, (std::vector<int32_t>{0}));
}

}  // namespace
}  // namespace stitchlab::sim
