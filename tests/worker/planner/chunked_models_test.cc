// The chunked planners' networks: Diffusion Policy's Chi U-Net (CleanDiffuser's reference
// parameter counts, its observation encoder, its option checks) and CompDiffuser's chunk
// network, which reads its neighbours' overlaps. The monolithic networks: models_test.cc.
#include <memory>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "testing/planner_models.h"
#include "worker/planner/models/model_factory.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {
namespace {

using ::testing::HasSubstr;

using testing::Make;
using ChunkedModelsTest = testing::PlannerModelTest;

double MaxAbs(const torch::Tensor& a) { return a.abs().max().item<double>(); }

ModelOptions SmallUNet() {
  ModelOptions options;
  options.architecture = Architecture::kUNet;
  options.unet.model_dim = 16;
  options.time_embedding_dim = 16;
  return options;
}

// Diffusion Policy's backbone at CleanDiffuser's configuration (pipelines/dp_pusht.py:
// ChiUNet1d(act_dim, obs_dim, To, model_dim=256, emb_dim=256, dim_mult=[1, 2, 2],
// obs_as_global_cond=True), kernel 5), counted layer by layer from
// cleandiffuser/nn_diffusion/chiunet.py for this project's state planners (act_dim = obs_dim =
// the state dimension): Maze To 1, D 2: 68,880,642; Well-Plate To 2, D 4: 68,885,764;
// Block-Stack To 6, D 4: 68,889,860. Without the observation encoder (the maze's inpainting
// form) the FiLM layers read E = 256 instead of 2E: 65,209,858.
TEST_F(ChunkedModelsTest, ChiUNetHasCleanDiffusersParameterCounts) {
  struct Case {
    int64_t state_dim, observation_states, expected;
  };
  for (const Case& c :
       {Case{2, 1, 68880642}, Case{4, 2, 68885764}, Case{4, 6, 68889860}, Case{2, 0, 65209858}}) {
    ModelOptions options;
    options.architecture = Architecture::kChiUNet;
    options.chi_unet.observation_states = c.observation_states;
    std::shared_ptr<DenoiserImpl> model = Make(options, c.state_dim, 16);
    ASSERT_NE(model, nullptr);
    EXPECT_EQ(CountParameters(*model), c.expected) << "To " << c.observation_states;
    EXPECT_EQ(model->condition_states(), c.observation_states);
  }
}

ModelOptions SmallChiUNet(int64_t observation_states) {
  ModelOptions options;
  options.architecture = Architecture::kChiUNet;
  options.chi_unet.model_dim = 16;
  options.chi_unet.dim_mults = {1, 2};
  options.chi_unet.kernel_size = 3;
  options.chi_unet.observation_states = observation_states;
  options.time_embedding_dim = 16;
  return options;
}

TEST_F(ChunkedModelsTest, ChiUNetReadsItsObservationHistoryAndOnlyThat) {
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({3, 16, 2}), t = torch::full({3}, 500.0f);
  std::shared_ptr<DenoiserImpl> conditioned = Make(SmallChiUNet(2), 2, 16);
  ASSERT_NE(conditioned, nullptr);
  const torch::Tensor history = torch::randn({3, 2, 2});
  const torch::Tensor out = conditioned->ConditionedForward(x, t, history);
  EXPECT_EQ(out.sizes(), x.sizes());
  EXPECT_TRUE(torch::equal(out, conditioned->ConditionedForward(x, t, history.clone())));
  // Another history, another output: in every sample, at every time step.
  const torch::Tensor moved = conditioned->ConditionedForward(x, t, history + 0.5);
  EXPECT_GT((out - moved).abs().sum(2).min().item<double>(), 0);
  // The older of the two observations matters too.
  torch::Tensor older = history.clone();
  older.select(1, 0).add_(0.5);
  EXPECT_GT(MaxAbs(out - conditioned->ConditionedForward(x, t, older)), 1e-6);

  // Fourier features of the states widen the first blocks' input only.
  ModelOptions fourier = SmallChiUNet(0);
  fourier.chi_unet.fourier_features = 8;
  const int64_t widened =
      CountParameters(*Make(fourier, 2, 16)) - CountParameters(*Make(SmallChiUNet(0), 2, 16));
  EXPECT_EQ(widened, 2 * 8 * 2 * 16 * (3 + 1));  // 32 more input channels: conv k3 and 1×1.

  // Without an encoder the history is ignored; the plan is all the network reads.
  std::shared_ptr<DenoiserImpl> plain = Make(SmallChiUNet(0), 2, 16);
  ASSERT_NE(plain, nullptr);
  EXPECT_EQ(plain->condition_states(), 0);
  EXPECT_TRUE(torch::equal(plain->forward(x, t), plain->ConditionedForward(x, t, history)));
  EXPECT_FALSE(torch::equal(plain->forward(x, t), plain->forward(x + 0.1, t)));
}

// The goal joins the encoder's input (CleanDiffuser's global_cond = cat(observation, goal)): D
// more inputs to Linear(·, E), so the maze's To 1 network gains 2 · 256 weights; without a
// history the goal alone is the encoder's input, of the To 1 network's size.
TEST_F(ChunkedModelsTest, ChiUNetReadsItsGoalAfterItsHistory) {
  for (const auto& [history, expected] : {std::pair<int64_t, int64_t>{1, 68880642 + 2 * 256},
                                          std::pair<int64_t, int64_t>{0, 68880642}}) {
    ModelOptions options;
    options.architecture = Architecture::kChiUNet;
    options.chi_unet.observation_states = history;
    options.chi_unet.goal_condition = true;
    std::shared_ptr<DenoiserImpl> model = Make(options, 2, 16);
    ASSERT_NE(model, nullptr);
    EXPECT_EQ(CountParameters(*model), expected) << "To " << history;
    EXPECT_TRUE(model->reads_goal());
    EXPECT_EQ(model->condition_states(), history);
  }

  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({3, 16, 2}), t = torch::full({3}, 500.0f);
  ModelOptions options = SmallChiUNet(2);
  options.chi_unet.goal_condition = true;
  std::shared_ptr<DenoiserImpl> model = Make(options, 2, 16);
  ASSERT_NE(model, nullptr);
  const torch::Tensor condition = torch::randn({3, 3, 2});  // two observations, then the goal.
  const torch::Tensor out = model->ConditionedForward(x, t, condition);
  EXPECT_TRUE(torch::equal(out, model->ConditionedForward(x, t, condition.clone())));
  // Another goal, the same history: another output in every sample, at every time step.
  torch::Tensor moved = condition.clone();
  moved.select(1, 2).add_(0.5);
  EXPECT_GT((out - model->ConditionedForward(x, t, moved)).abs().sum(2).min().item<double>(), 0);
  // A condition without its goal row is refused, not read as a shorter history.
  EXPECT_THROW(model->ConditionedForward(x, t, condition.slice(1, 0, 2)), c10::Error);
  EXPECT_FALSE(Make(SmallChiUNet(2), 2, 16)->reads_goal());
}

TEST_F(ChunkedModelsTest, ChiUNetOptionsOutOfRangeAreRefusedNamingTheField) {
  ModelOptions options = SmallChiUNet(0);
  absl::StatusOr<std::shared_ptr<DenoiserImpl>> model = MakeDenoiser(options, 2, 17);
  ASSERT_FALSE(model.ok());
  EXPECT_THAT(std::string(model.status().message()),
              HasSubstr("chi_unet: horizon 17 must be divisible by 2"));
  options.chi_unet.kernel_size = 4;
  EXPECT_THAT(std::string(MakeDenoiser(options, 2, 16).status().message()),
              HasSubstr("chi_unet: kernel_size 4 must be odd"));
  options = SmallChiUNet(0);
  options.integer_time_embedding = true;
  EXPECT_THAT(std::string(MakeDenoiser(options, 2, 16).status().message()),
              HasSubstr("chi_unet: integer_time_embedding"));
  options = SmallChiUNet(0);
  options.chi_unet.goal_condition = true;
  options.neighbour_overlap = 4;
  EXPECT_THAT(std::string(MakeDenoiser(options, 2, 16).status().message()),
              HasSubstr("not an observation history or a goal"));
}

// CompDiffuser's chunk network: the backbone at horizon + 2N, the chunk's part of its output,
// and an output that moves with the neighbours' overlaps.
TEST_F(ChunkedModelsTest, ANeighbourConditionedChunkReadsItsNeighboursOverlaps) {
  torch::NoGradGuard no_grad;
  ModelOptions options = SmallUNet();
  options.neighbour_overlap = 4;
  std::shared_ptr<DenoiserImpl> chunk = Make(options, 2, 16);
  ASSERT_NE(chunk, nullptr);
  EXPECT_EQ(chunk->neighbour_overlap(), 4);
  ModelOptions backbone = SmallUNet();
  EXPECT_EQ(CountParameters(*chunk), CountParameters(*Make(backbone, 2, 24)));
  const torch::Tensor x = torch::randn({3, 16, 2}), t = torch::full({3}, 300.0f);
  const torch::Tensor neighbours = torch::randn({3, 8, 2});
  const torch::Tensor out = chunk->ConditionedForward(x, t, neighbours);
  EXPECT_EQ(out.sizes(), x.sizes());
  // Either neighbour changes the chunk's output.
  torch::Tensor previous = neighbours.clone(), next = neighbours.clone();
  previous.slice(1, 0, 4).add_(1.0);
  next.slice(1, 4, 8).add_(1.0);
  const torch::Tensor by_previous = (chunk->ConditionedForward(x, t, previous) - out).abs();
  const torch::Tensor by_next = (chunk->ConditionedForward(x, t, next) - out).abs();
  EXPECT_GT(by_previous.max().item<double>(), 1e-4);
  EXPECT_GT(by_next.max().item<double>(), 1e-4);
  // On its own a chunk stands in for its neighbours with its own ends.
  EXPECT_TRUE(torch::allclose(
      chunk->forward(x, t),
      chunk->ConditionedForward(x, t, torch::cat({x.slice(1, 0, 4), x.slice(1, 12, 16)}, 1))));
  options.neighbour_overlap = 9;
  EXPECT_THAT(std::string(MakeDenoiser(options, 2, 16).status().message()),
              HasSubstr("neighbour_overlap 9 must be in [0, horizon / 2]"));
}

}  // namespace
}  // namespace stitchlab::planner
