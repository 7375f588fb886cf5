#include "sim/lights.h"

#include <gtest/gtest.h>

#include <set>
#include <thread>

namespace stitchlab::sim {
namespace {

TEST(LightsTest, DemonstrationsLightWhatTheyPressAndReplayThroughTheController) {
  const Lights task = Lights::Create({}).value();
  const std::vector<Demonstration> demos = task.Demonstrate(6, 9);
  std::set<std::vector<int32_t>> distinct;
  for (const Demonstration& demo : demos) {
    EXPECT_EQ(demo.described.size(), 6u);
    EXPECT_TRUE(demo.rollout.succeeded);
    EXPECT_EQ(demo.rollout.primitives, demo.described);
    const Rollout replay = task.Execute(demo.rollout.executed);
    EXPECT_EQ(replay.primitives, demo.described);
    distinct.insert(demo.described);
  }
  EXPECT_GT(distinct.size(), 1u);
}

TEST(LightsTest, HoveringAboveAButtonOrPressingItTwiceLightsItOnce) {
  const Lights task = Lights::Create({}, 1).value();
  std::vector<Keypoint> hover = task.PressKeypoints({5});
  hover.erase(hover.begin() + 1);  // no descent onto the cap.
  EXPECT_TRUE(task.FollowKeypoints(hover, task.scene().home).primitives.empty());
  const Rollout twice = task.FollowKeypoints(task.PressKeypoints({5, 5}), task.scene().home);
  EXPECT_EQ(twice.primitives, (std::vector<int32_t>{5}));
  EXPECT_TRUE(twice.succeeded);
}

// One task, rollouts on several threads at once (as sample jobs run them): each the same as
// when run alone.
TEST(LightsTest, RolloutsOnSeveralThreadsMatchSequentialOnes) {
  const Lights task = Lights::Create({}, 2).value();
  const std::vector<Demonstration> demos = task.Demonstrate(4, 3);
  std::vector<Rollout> parallel(demos.size());
  std::vector<std::thread> pool;
  for (size_t i = 0; i < demos.size(); ++i) {
    pool.emplace_back([&, i] { parallel[i] = task.Execute(demos[i].rollout.executed); });
  }
  for (std::thread& t : pool) t.join();
  for (size_t i = 0; i < demos.size(); ++i) {
    const Rollout alone = task.Execute(demos[i].rollout.executed);
    EXPECT_EQ(parallel[i].executed.states, alone.executed.states);
    EXPECT_EQ(parallel[i].primitives, demos[i].described);
  }
}

TEST(LightsTest, PressesOutOfRangeNameTheField) {
  EXPECT_NE(Lights::Create({}, 0).status().message().find("task.presses"), std::string::npos);
  EXPECT_NE(Lights::Create({}, 17).status().message().find("task.presses"), std::string::npos);
}

}  // namespace
}  // namespace stitchlab::sim
