// Diffusion Policy's Chi U-Net on the fast path (worker/planner/fast/fast_chi_unet.h) against
// the reference modules it must reproduce: same parameters from the same seed; outputs and
// gradients (through the FiLM, the observation encoder and the goal row) within float32
// tolerances and close under BF16 compute; training steps in a row; inference after in-place
// parameter changes; two threads; checkpoints of either path in the other; and the same
// network as CompDiffuser's chunk backbone.
#include "worker/planner/fast/fast_chi_unet.h"

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "testing/path_comparison.h"
#include "worker/planner/models/model_factory.h"
#include "worker/planner/precision.h"
#include "worker/planner/torch.h"
#include "worker/planner/train/trainer.h"

namespace stitchlab::planner {
namespace {

using testing::ExpectInferenceFollowsParametersChangedInPlace;
using testing::ExpectStepsAfterStepsMatch;
using testing::ExpectTwoThreadsComputeWhatOneComputes;
using testing::RelativeError;

constexpr int64_t kStateDim = 2, kHorizon = 24, kBatch = 3;

struct Case {
  std::string name;
  int64_t observation_states = 0;
  bool goal = false;
  int64_t fourier = 0;
  int64_t neighbour_overlap = 0;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

ModelOptions ChiOptionsFor(const Case& c, Kernels kernels) {
  ModelOptions options;
  options.architecture = Architecture::kChiUNet;
  options.chi_unet.model_dim = 8;
  options.chi_unet.dim_mults = {1, 2, 3};  // widths 8, 16, 24: GroupNorm groups 2, 4, 6
  options.chi_unet.kernel_size = 5;
  options.chi_unet.observation_states = c.observation_states;
  options.chi_unet.goal_condition = c.goal;
  options.chi_unet.fourier_features = c.fourier;
  options.neighbour_overlap = c.neighbour_overlap;
  options.time_embedding_dim = 8;
  options.kernels = kernels;
  return options;
}

std::shared_ptr<DenoiserImpl> Build(const Case& c, Kernels kernels) {
  torch::manual_seed(7);
  absl::StatusOr<std::shared_ptr<DenoiserImpl>> model =
      MakeDenoiser(ChiOptionsFor(c, kernels), kStateDim, kHorizon);
  EXPECT_TRUE(model.ok()) << model.status();
  return model.ok() ? *model : nullptr;
}

// The network's condition for the case, fixed: the history and goal rows, or the neighbours'
// overlaps; undefined when the network reads none.
torch::Tensor ConditionOf(const DenoiserImpl& model) {
  const int64_t rows =
      model.condition_states() + (model.reads_goal() ? 1 : 0) + 2 * model.neighbour_overlap();
  if (rows == 0) return {};
  torch::manual_seed(13);
  return torch::randn({kBatch, rows, kStateDim});
}

struct Pass {
  torch::Tensor output, x_grad, condition_grad;
  std::vector<torch::Tensor> grads;
};

// Forward on fixed inputs at t = 3, 250, 999 (with the case's condition), then backward of
// Σ output·r: the output, dL/dx, dL/dcondition and every dL/dθ.
Pass ForwardBackward(DenoiserImpl& model, bool bf16) {
  torch::manual_seed(11);
  torch::Tensor x = torch::randn({kBatch, kHorizon, kStateDim}).requires_grad_(true);
  const torch::Tensor t = torch::tensor({3.0f, 250.0f, 999.0f});
  const torch::Tensor r = torch::randn({kBatch, kHorizon, kStateDim});
  torch::Tensor condition = ConditionOf(model);
  if (condition.defined()) condition.requires_grad_(true);
  model.zero_grad();
  Pass pass;
  {
    ScopedBf16Compute compute(bf16);
    pass.output = model.Predict(x, t, condition);
  }
  (pass.output * r).sum().backward();
  pass.x_grad = x.grad().clone();
  if (condition.defined()) pass.condition_grad = condition.grad().clone();
  for (const torch::Tensor& p : model.parameters()) pass.grads.push_back(p.grad().clone());
  pass.output = pass.output.detach();
  return pass;
}

class FastChiUNetTest : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override { torch::set_num_threads(1); }
};

TEST_P(FastChiUNetTest, MatchesTheReferenceInFloat32AndStaysCloseUnderBf16) {
  auto fast = Build(GetParam(), Kernels::kFast);
  auto reference = Build(GetParam(), Kernels::kReference);
  ASSERT_NE(fast, nullptr);
  ASSERT_NE(reference, nullptr);
  const auto a = fast->named_parameters(true), b = reference->named_parameters(true);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].key(), b[i].key());
    EXPECT_TRUE(torch::equal(a[i].value(), b[i].value())) << a[i].key();
  }
  const Pass f = ForwardBackward(*fast, false), r = ForwardBackward(*reference, false);
  EXPECT_GT(RelativeError(f.output, torch::zeros_like(f.output)), 0.0);
  EXPECT_LT(RelativeError(f.output, r.output), 2e-5);
  EXPECT_LT(RelativeError(f.x_grad, r.x_grad), 2e-5);
  if (r.condition_grad.defined()) {
    EXPECT_LT(RelativeError(f.condition_grad, r.condition_grad), 5e-5);
  }
  for (size_t i = 0; i < r.grads.size(); ++i) {
    EXPECT_LT(RelativeError(f.grads[i], r.grads[i]), 5e-5) << b[i].key();
  }
  const Pass fb = ForwardBackward(*fast, true);
  EXPECT_LT(RelativeError(fb.output, r.output), 0.05);
  EXPECT_LT(RelativeError(fb.x_grad, r.x_grad), 0.08);
}

// Training steps one after the other: each step's forward must read the weights the last step
// left (the joint FiLM projection and the upsampling phases are made anew under grad mode).
TEST_P(FastChiUNetTest, StepsAfterStepsMatchTheReference) {
  ExpectStepsAfterStepsMatch(*Build(GetParam(), Kernels::kFast),
                             *Build(GetParam(), Kernels::kReference),
                             [](DenoiserImpl& model) { return ForwardBackward(model, false); });
}

// Without grad mode the derived weights (the joint FiLM projection, the upsampling phases) and
// the packed convolution weights are kept: each must follow a change of the parameters.
TEST_P(FastChiUNetTest, InferenceFollowsParametersChangedInPlace) {
  auto fast = Build(GetParam(), Kernels::kFast);
  auto reference = Build(GetParam(), Kernels::kReference);
  torch::manual_seed(5);
  const torch::Tensor x = torch::randn({kBatch, kHorizon, kStateDim});
  const torch::Tensor t = torch::tensor({3.0f, 250.0f, 999.0f});
  const torch::Tensor condition = ConditionOf(*reference);
  ExpectInferenceFollowsParametersChangedInPlace(
      *fast, *reference, [&](DenoiserImpl& model) { return model.Predict(x, t, condition); });
}

INSTANTIATE_TEST_SUITE_P(
    Conditions, FastChiUNetTest,
    ::testing::Values(Case{"Inpainted"}, Case{"History", 2}, Case{"HistoryAndGoal", 1, true},
                      Case{"Fourier", 0, false, 2}, Case{"ChunkBackbone", 0, false, 0, 4}),
    [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

TEST(FastChiUNetPathTest, TheFastPathBuildsIt) {
  const Case history{"History", 2};
  EXPECT_NE(std::dynamic_pointer_cast<FastChiUNetImpl>(Build(history, Kernels::kFast)), nullptr);
  EXPECT_EQ(std::dynamic_pointer_cast<FastChiUNetImpl>(Build(history, Kernels::kReference)),
            nullptr);
}

TEST(FastChiUNetPathTest, TwoThreadsComputeWhatOneThreadComputes) {
  ExpectTwoThreadsComputeWhatOneComputes(*Build(Case{"Inpainted"}, Kernels::kFast), kHorizon,
                                         kStateDim);
}

std::vector<torch::Tensor> Trajectories() {
  torch::manual_seed(3);
  std::vector<torch::Tensor> out;
  for (int i = 0; i < 4; ++i) out.push_back(torch::randn({40, kStateDim}).cumsum(0));
  return out;
}

// A Diffusion Policy network trained a few steps on one path resumes on the other with the
// same weights, and trains on.
TEST(FastChiUNetPathTest, CheckpointsOfEitherPathLoadInTheOther) {
  const std::vector<torch::Tensor> data = Trajectories();
  const Case history{"History", 2};
  TrainOptions train;
  train.steps = 6;
  train.batch_size = 4;
  train.horizon = kHorizon;
  for (Kernels writer : {Kernels::kFast, Kernels::kReference}) {
    const Kernels reader = writer == Kernels::kFast ? Kernels::kReference : Kernels::kFast;
    auto trainer = Trainer::Create(Build(history, writer), "config", data, {}, train);
    ASSERT_TRUE(trainer.ok()) << trainer.status();
    for (int i = 0; i < 3; ++i) ASSERT_TRUE((*trainer)->Step().ok());
    absl::StatusOr<std::string> bytes = (*trainer)->SaveCheckpoint();
    ASSERT_TRUE(bytes.ok()) << bytes.status();
    auto resumed = Trainer::Resume(
        *bytes,
        [&](const Checkpoint&) {
          return MakeDenoiser(ChiOptionsFor(history, reader), kStateDim, kHorizon);
        },
        data);
    ASSERT_TRUE(resumed.ok()) << resumed.status();
    EXPECT_EQ((*resumed)->step(), 3);
    torch::manual_seed(5);
    const torch::Tensor x = torch::randn({kBatch, kHorizon, kStateDim});
    const torch::Tensor t = torch::tensor({10.0f, 500.0f, 900.0f});
    const torch::Tensor condition = torch::randn({kBatch, 2, kStateDim});
    {
      torch::NoGradGuard no_grad;
      EXPECT_LT(RelativeError((*resumed)->model()->Predict(x, t, condition),
                              (*trainer)->model()->Predict(x, t, condition)),
                2e-5);
    }
    const absl::Status trained = (*resumed)->Train();
    EXPECT_TRUE(trained.ok()) << trained;
    EXPECT_EQ((*resumed)->step(), 6);
  }
}

}  // namespace
}  // namespace stitchlab::planner
