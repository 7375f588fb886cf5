// The order in which CompDiffuser's chunks take their denoising steps (ChunkedPlan::schedule),
// on a hand-made chunk network whose clean estimate is its previous neighbour's last state:
// what each chunk reads at each step, and how far the start travels in one step.
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "worker/planner/diffusion/chunked.h"
#include "worker/planner/diffusion/diffusion.h"
#include "worker/planner/diffusion/sampler.h"

namespace stitchlab::planner {
namespace {

using ::testing::HasSubstr;

constexpr int64_t kOverlap = 2, kHorizon = 6, kDim = 2, kChunks = 4, kBatch = 3;

// Predicts every state of a chunk as its previous neighbour's last overlap state, and records
// each call's input and neighbours.
struct FollowsItsPredecessor : DenoiserImpl {
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor&) override {
    ADD_FAILURE() << "a chunk network is sampled through ConditionedForward";
    return torch::zeros_like(x);
  }
  torch::Tensor ConditionedForward(const torch::Tensor& x, const torch::Tensor&,
                                   const torch::Tensor& neighbours) override {
    inputs.push_back(x.clone());
    conditions.push_back(neighbours.clone());
    return neighbours.slice(1, kOverlap - 1, kOverlap).expand_as(x).clone();
  }
  int64_t neighbour_overlap() const override { return kOverlap; }
  std::vector<torch::Tensor> inputs, conditions;
};

class ChunkedSamplingTest : public ::testing::Test {
 protected:
  void SetUp() override { torch::set_num_threads(1); }

  // DDIM without clipping, clean prediction: each step lands on the network's estimate
  // re-noised by the predicted noise; the last lands on the estimate itself.
  Sampler MakeSampler(int64_t steps) const {
    const Diffusion diffusion = *Diffusion::Create({.prediction = Prediction::kClean});
    return *Sampler::Create(
        diffusion, {.kind = SamplerKind::kDdim, .steps = steps, .temperature = 1.0, .clip = 0});
  }
  ChunkedPlan Plan(ChunkSchedule schedule) const {
    ChunkedPlan plan;
    plan.chunks = kChunks;
    plan.start = torch::full({kBatch, kDim}, 0.5f);
    plan.schedule = schedule;
    return plan;
  }
};

TEST_F(ChunkedSamplingTest, InterleavedChunksReadTheirPredecessorAlreadySteppedAndSuccessorNot) {
  FollowsItsPredecessor model;
  torch::Generator generator = MakeGenerator(1);
  const int64_t steps = 3;
  ASSERT_TRUE(SampleChunks(MakeSampler(steps), model, kBatch, kHorizon, kDim,
                           Plan(ChunkSchedule::kInterleaved), generator)
                  .ok());
  // One call of the batch per chunk and step, chunks first to last.
  ASSERT_EQ(model.inputs.size(), static_cast<size_t>(steps * kChunks));
  const auto call = [&](int64_t step, int64_t chunk) { return step * kChunks + chunk; };
  for (int64_t step = 0; step + 1 < steps; ++step) {
    for (int64_t c = 0; c < kChunks; ++c) {
      const torch::Tensor& seen = model.conditions[call(step, c)];
      ASSERT_EQ(seen.sizes(), (std::vector<int64_t>{kBatch, 2 * kOverlap, kDim}));
      EXPECT_EQ(model.inputs[call(step, c)].size(0), kBatch);
      if (c > 0) {  // the predecessor's overlap as it enters the next step: already stepped.
        EXPECT_TRUE(torch::equal(seen.slice(1, 0, kOverlap),
                                 model.inputs[call(step + 1, c - 1)].slice(1, kHorizon - kOverlap)))
            << "step " << step << ", chunk " << c;
      }
      if (c + 1 < kChunks) {  // the successor's overlap as this step found it: not yet.
        EXPECT_TRUE(torch::equal(seen.slice(1, kOverlap),
                                 model.inputs[call(step, c + 1)].slice(1, 0, kOverlap)))
            << "step " << step << ", chunk " << c;
      }
    }
  }
}

// One step from the top level to the clean one: each chunk becomes its predecessor's last
// state. Interleaved, the first chunk's last state runs through every chunk in that step; in
// parallel, each chunk takes its predecessor's initial noise, so the chunks differ.
TEST_F(ChunkedSamplingTest, TheFirstChunkReachesTheLastInOneInterleavedStepNotInParallel) {
  for (ChunkSchedule schedule : {ChunkSchedule::kInterleaved, ChunkSchedule::kParallel}) {
    FollowsItsPredecessor model;
    torch::Generator generator = MakeGenerator(2);
    const torch::Tensor chunks =
        *SampleChunks(MakeSampler(1), model, kBatch, kHorizon, kDim, Plan(schedule), generator);
    ASSERT_EQ(chunks.sizes(), (std::vector<int64_t>{kBatch, kChunks, kHorizon, kDim}));
    // The start is inpainted as the first state.
    EXPECT_TRUE(
        torch::allclose(chunks.select(1, 0).select(1, 0), torch::full({kBatch, kDim}, 0.5f)));
    const torch::Tensor first_last = chunks.select(1, 0).select(1, kHorizon - 1);
    for (int64_t c = 1; c < kChunks; ++c) {
      const torch::Tensor chunk = chunks.select(1, c);
      const torch::Tensor reached = first_last.unsqueeze(1).expand_as(chunk);
      if (schedule == ChunkSchedule::kInterleaved) {
        EXPECT_TRUE(torch::allclose(chunk, reached)) << "chunk " << c;
      } else {
        EXPECT_FALSE(torch::allclose(chunk, reached)) << "chunk " << c;
        const torch::Tensor initial = model.inputs[0].view({kBatch, kChunks, kHorizon, kDim});
        const torch::Tensor predecessor = initial.select(1, c - 1).select(1, kHorizon - 1);
        EXPECT_TRUE(torch::allclose(chunk, predecessor.unsqueeze(1).expand_as(chunk)))
            << "chunk " << c;
      }
    }
  }
}

TEST_F(ChunkedSamplingTest, TheInterleavedScheduleRefusesSamplerHooks) {
  FollowsItsPredecessor model;
  torch::Generator generator = MakeGenerator(3);
  SampleHooks hooks;
  hooks.gradients = true;
  const absl::StatusOr<torch::Tensor> refused =
      SampleChunks(MakeSampler(2), model, kBatch, kHorizon, kDim, Plan(ChunkSchedule::kInterleaved),
                   generator, hooks);
  ASSERT_FALSE(refused.ok());
  EXPECT_THAT(refused.status().message(), HasSubstr("sample.chunk_schedule"));
}

}  // namespace
}  // namespace stitchlab::planner
