// Tests of worker/planner/train's data side: the normaliser, skip-planning windows, upsampling
// and shift augmentation.
#include "worker/planner/train/windows.h"

#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "worker/planner/diffusion/diffusion.h"
#include "worker/planner/torch.h"
#include "worker/planner/train/normalizer.h"

namespace stitchlab::planner {
namespace {

using ::testing::HasSubstr;

class WindowsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::set_num_threads(1);
    torch::manual_seed(0);
  }
};

TEST_F(WindowsTest, NormalizerMapsToUnitBoxAndBack) {
  torch::Tensor a = torch::rand({20, 3}) * 10 - 4;
  torch::Tensor b = torch::rand({7, 3}) * 3;
  a.select(1, 2).fill_(2.5);  // a constant dimension
  b.select(1, 2).fill_(2.5);
  Normalizer normalizer = *Normalizer::Fit({a, b});
  const torch::Tensor all = torch::cat({a, b}, 0);
  const torch::Tensor y = normalizer.Normalize(all);
  EXPECT_TRUE(torch::allclose(std::get<0>(y.slice(1, 0, 2).min(0)), torch::full({2}, -1.0f)));
  EXPECT_TRUE(torch::allclose(std::get<0>(y.slice(1, 0, 2).max(0)), torch::full({2}, 1.0f)));
  EXPECT_TRUE(torch::equal(y.select(1, 2), torch::zeros({27})));
  EXPECT_TRUE(torch::allclose(normalizer.Unnormalize(y), all, 1e-5, 1e-6));
  // Batched plans [B, H, D] broadcast over the last dimension.
  const torch::Tensor plans = torch::randn({4, 5, 3});
  EXPECT_TRUE(
      torch::allclose(normalizer.Unnormalize(normalizer.Normalize(plans)), plans, 1e-5, 1e-5));
  const Normalizer identity = Normalizer::Identity(3);
  EXPECT_TRUE(torch::equal(identity.Normalize(plans), plans));
  EXPECT_TRUE(torch::equal(identity.Unnormalize(plans), plans));
  Normalizer restored = *Normalizer::FromBounds(normalizer.min(), normalizer.max());
  EXPECT_TRUE(torch::equal(restored.Normalize(all), y));
  EXPECT_FALSE(Normalizer::FromBounds(torch::ones({2}), torch::zeros({2})).ok());
  EXPECT_FALSE(Normalizer::Fit({}).ok());
}

TEST_F(WindowsTest, SkipPlanningWindows) {
  // States hold their own index, so a window shows which states it took.
  const torch::Tensor long_one = torch::arange(20, torch::kFloat32).unsqueeze(1);
  const torch::Tensor short_one = torch::arange(100, 105, torch::kFloat32).unsqueeze(1);
  WindowDataset windows = *WindowDataset::Create({long_one, short_one}, 4, 3);
  EXPECT_EQ(windows.span(), 10);
  EXPECT_EQ(windows.size(), 11 + 1);  // starts 0 … 10 inside the first; one padded window
  EXPECT_EQ(windows.Window(0).sizes(), (std::vector<int64_t>{4, 1}));
  EXPECT_TRUE(torch::equal(windows.Window(2).squeeze(1), torch::tensor({2.0f, 5.0f, 8.0f, 11.0f})));
  EXPECT_TRUE(
      torch::equal(windows.Window(10).squeeze(1), torch::tensor({10.0f, 13.0f, 16.0f, 19.0f})));
  EXPECT_TRUE(
      torch::equal(windows.Window(11).squeeze(1), torch::tensor({100.0f, 103.0f, 104.0f, 104.0f})));
  EXPECT_TRUE(torch::equal(SkipWindow(long_one, 2, 4, 3), windows.Window(2)));
  torch::Generator generator = MakeGenerator(1);
  EXPECT_EQ(windows.Sample(5, generator).sizes(), (std::vector<int64_t>{5, 4, 1}));
  // A window's goal is its trajectory's last state, whichever window of it was drawn.
  EXPECT_TRUE(torch::equal(windows.Goals(torch::tensor({0, 10, 11}, torch::kLong)).squeeze(1),
                           torch::tensor({19.0f, 19.0f, 104.0f})));
  EXPECT_FALSE(WindowDataset::Create({long_one}, 0, 3).ok());
  EXPECT_THAT(WindowDataset::Create({long_one}, 4, 0).status().message(), HasSubstr("train.skip"));
}

// train.start_windows: a share of the draws are windows that begin where a trajectory begins.
TEST_F(WindowsTest, StartWindowsBeginWhereATrajectoryBegins) {
  // Three trajectories of 20 states whose first coordinate is 100·i + t: 17 windows each.
  std::vector<torch::Tensor> trajectories;
  for (int i = 0; i < 3; ++i) {
    trajectories.push_back(
        torch::stack({torch::arange(20, torch::kFloat32) + 100 * i, torch::zeros({20})}, 1));
  }
  const WindowDataset data = *WindowDataset::Create(trajectories, 4, 1);
  const auto starts_at_a_beginning = [](const torch::Tensor& windows) {
    const torch::Tensor first = windows.select(2, 0).select(1, 0);
    return torch::fmod(first, 100).eq(0).sum().item<int64_t>();
  };
  torch::Generator generator = MakeGenerator(4);
  EXPECT_EQ(starts_at_a_beginning(data.Sample(500, 1.0, generator)), 500);
  // Half replaced, and 3 of the 51 windows are first windows anyway: about 0.5 + 0.5 · 3/51.
  const int64_t half = starts_at_a_beginning(data.Sample(2000, 0.5, generator));
  EXPECT_NEAR(half / 2000.0, 0.5 + 0.5 * 3 / 51.0, 0.05);
  // Every trajectory's beginning is drawn.
  const torch::Tensor firsts = data.Sample(300, 1.0, generator).select(2, 0).select(1, 0);
  for (float begin : {0.0f, 100.0f, 200.0f}) {
    EXPECT_GT(firsts.eq(begin).sum().item<int64_t>(), 50) << begin;
  }
  // 0: the uniform draws exactly.
  torch::Generator a = MakeGenerator(9), b = MakeGenerator(9);
  EXPECT_TRUE(torch::equal(data.Sample(64, 0.0, a), data.Sample(64, b)));
  // Draw gives the indices Sample gathers, from the same draws.
  for (double share : {0.0, 0.5}) {
    torch::Generator c = MakeGenerator(5), d = MakeGenerator(5);
    EXPECT_TRUE(torch::equal(data.Gather(data.Draw(64, share, c)), data.Sample(64, share, d)));
  }
}

TEST_F(WindowsTest, UpsamplingReproducesLinearTrajectories) {
  // Exactly representable: integer states, skip 8 (weights r/8).
  const torch::Tensor plan = (torch::arange(6, torch::kFloat32) * 8).unsqueeze(1);
  EXPECT_TRUE(torch::equal(Upsample(plan, 8), torch::arange(41, torch::kFloat32).unsqueeze(1)));
  // A general line in 2-D, batched.
  const torch::Tensor t = torch::arange(0, 64, 4, torch::kFloat32).unsqueeze(1);
  const torch::Tensor line = torch::cat({0.3 * t - 1.0, -0.05 * t + 0.7}, 1).unsqueeze(0);
  const torch::Tensor full = Upsample(line.expand({3, 16, 2}), 4);
  const torch::Tensor dense = torch::arange(61, torch::kFloat32).unsqueeze(1);
  const torch::Tensor expected = torch::cat({0.3 * dense - 1.0, -0.05 * dense + 0.7}, 1);
  ASSERT_EQ(full.sizes(), (std::vector<int64_t>{3, 61, 2}));
  EXPECT_TRUE(torch::allclose(full[2], expected, 1e-5, 1e-6));
  // Longer than the plan: the last state repeats; shorter: truncated.
  const torch::Tensor padded = Upsample(plan, 8, 45);
  EXPECT_TRUE(torch::equal(padded.slice(0, 40).squeeze(1), torch::full({5}, 40.0f)));
  EXPECT_EQ(Upsample(plan, 8, 10).size(0), 10);
}

TEST_F(WindowsTest, ShiftAugmentationDropsAndPads) {
  const torch::Tensor window = torch::arange(8, torch::kFloat32).view({1, 8, 1});
  EXPECT_TRUE(torch::equal(Shift(window, torch::tensor({3}, torch::kLong)).flatten(),
                           torch::tensor({3.0f, 4.0f, 5.0f, 6.0f, 7.0f, 7.0f, 7.0f, 7.0f})));
  EXPECT_TRUE(torch::equal(Shift(window, torch::tensor({8}, torch::kLong)).flatten(),
                           torch::full({8}, 7.0f)));
  const torch::Tensor batch = window.expand({64, 8, 2}).contiguous();
  torch::Generator g1 = MakeGenerator(9), g2 = MakeGenerator(9);
  const torch::Tensor shifted = ShiftAugment(batch, g1);
  EXPECT_TRUE(torch::equal(shifted, ShiftAugment(batch, g2)));  // seeded
  // Each row is the window shifted by some i in [1, 8]; both ends of the range occur.
  const torch::Tensor shifts = shifted.select(2, 0).select(1, 0).to(torch::kLong);
  EXPECT_GE(shifts.min().item<int64_t>(), 1);
  EXPECT_LE(shifts.max().item<int64_t>(), 7);  // i = 8 and i = 7 both start at the last state
  for (int64_t b = 0; b < 64; ++b) {
    EXPECT_TRUE(
        torch::equal(shifted[b], Shift(batch.slice(0, b, b + 1), shifts.slice(0, b, b + 1))[0]));
  }
  EXPECT_GT(std::get<0>(torch::_unique(shifts)).size(0), 4);
}

}  // namespace
}  // namespace stitchlab::planner
