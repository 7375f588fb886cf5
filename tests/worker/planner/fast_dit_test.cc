// The fast DiT (worker/planner/fast/fast_dit.h) against the reference DiTImpl: the same
// parameters from the same seed; with every parameter set away from the zero initialisation
// (which makes a fresh DiT output zeros), outputs, input and parameter gradients and one AdamW
// step within stated tolerances, in float32, under BF16 compute, without autograd and on two
// threads; checkpoints of either path load in the other.
#include "worker/planner/fast/fast_dit.h"

#include <memory>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "testing/path_comparison.h"
#include "testing/planner_models.h"
#include "worker/planner/fast/fused_ops.h"
#include "worker/planner/models/model_factory.h"
#include "worker/planner/torch.h"
#include "worker/planner/train/trainer.h"

namespace stitchlab::planner {
namespace {

using testing::ExpectTwoThreadsComputeWhatOneComputes;
using testing::ForwardBackward;
using testing::MaxAbs;
using testing::Pass;
using testing::RelativeError;
using testing::SmallDiTOptions;

constexpr int64_t kStateDim = 3, kHorizon = 12, kBatch = 3;

// A model of `kernels` (with `fourier` bands of state features on each token) whose parameters
// are all drawn from one seed, N(0, 0.2²): the same values on either path, none of them zero.
std::shared_ptr<DenoiserImpl> Build(Kernels kernels, int64_t fourier = 0) {
  ModelOptions options = SmallDiTOptions(kernels);
  options.dit.fourier_features = fourier;
  absl::StatusOr<std::shared_ptr<DenoiserImpl>> model =
      MakeSeededDenoiser(options, kStateDim, kHorizon, 7);
  EXPECT_TRUE(model.ok()) << model.status();
  torch::manual_seed(13);
  torch::NoGradGuard no_grad;
  for (torch::Tensor& p : (*model)->parameters()) p.normal_(0.0, 0.2);
  return *model;
}

Pass ForwardBackward(DenoiserImpl& model, bool bf16) {
  return ForwardBackward(model, bf16, kHorizon, kStateDim);
}

class FastDiTTest : public ::testing::Test {
 protected:
  void SetUp() override { torch::set_num_threads(1); }
};

TEST_F(FastDiTTest, BuildsTheReferencesParameters) {
  auto fast = MakeSeededDenoiser(SmallDiTOptions(Kernels::kFast), kStateDim, kHorizon, 7);
  auto reference = MakeSeededDenoiser(SmallDiTOptions(Kernels::kReference), kStateDim, kHorizon, 7);
  ASSERT_TRUE(fast.ok() && reference.ok());
  ASSERT_NE(dynamic_cast<FastDiTImpl*>(fast->get()), nullptr);
  ASSERT_EQ(dynamic_cast<FastDiTImpl*>(reference->get()), nullptr);
  const auto a = (*fast)->named_parameters(true), b = (*reference)->named_parameters(true);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].key(), b[i].key());
    EXPECT_TRUE(torch::equal(a[i].value(), b[i].value())) << a[i].key();
  }
}

TEST_F(FastDiTTest, Float32OutputsAndGradientsMatchTheReference) {
  auto fast = Build(Kernels::kFast);
  auto reference = Build(Kernels::kReference);
  const Pass f = ForwardBackward(*fast, false), r = ForwardBackward(*reference, false);
  ASSERT_GT(MaxAbs(r.output), 0.1);  // the test's parameters make a non-trivial network
  EXPECT_LT(RelativeError(f.output, r.output), 2e-5);
  EXPECT_LT(RelativeError(f.x_grad, r.x_grad), 2e-5);
  const auto names = reference->named_parameters(true);
  for (size_t i = 0; i < r.grads.size(); ++i) {
    ASSERT_GT(MaxAbs(r.grads[i]), 0.0) << names[i].key();
    EXPECT_LT(RelativeError(f.grads[i], r.grads[i]), 5e-5) << names[i].key();
  }
  torch::manual_seed(11);
  const torch::Tensor x = torch::randn({kBatch, kHorizon, kStateDim});
  const torch::Tensor t = torch::tensor({3.0f, 250.0f, 999.0f});
  torch::InferenceMode inference;
  EXPECT_TRUE(torch::equal(fast->forward(x, t), f.output));
}

// Fourier state features widen the token projection to D·(1 + 2K) inputs, on both paths.
TEST_F(FastDiTTest, FourierFeaturesMatchTheReference) {
  constexpr int64_t kBands = 2;
  auto fast = Build(Kernels::kFast, kBands);
  auto reference = Build(Kernels::kReference, kBands);
  const auto names = reference->named_parameters(true);
  ASSERT_TRUE(names.contains("x_proj.weight"));
  EXPECT_EQ(names["x_proj.weight"].size(1), kStateDim * (1 + 2 * kBands));
  const Pass f = ForwardBackward(*fast, false), r = ForwardBackward(*reference, false);
  const Pass plain = ForwardBackward(*Build(Kernels::kReference), false);
  EXPECT_GT(RelativeError(r.output, plain.output), 0.01);  // the features reach the output
  EXPECT_LT(RelativeError(f.output, r.output), 2e-5);
  EXPECT_LT(RelativeError(f.x_grad, r.x_grad), 2e-5);
  for (size_t i = 0; i < r.grads.size(); ++i) {
    EXPECT_LT(RelativeError(f.grads[i], r.grads[i]), 5e-5) << names[i].key();
  }
}

TEST_F(FastDiTTest, OneAdamWStepMatchesTheReference) {
  constexpr double kLearningRate = 1e-3;
  auto fast = Build(Kernels::kFast);
  auto reference = Build(Kernels::kReference);
  const Pass r = ForwardBackward(*reference, false);
  for (auto* model : {fast.get(), reference.get()}) {
    if (model == fast.get()) ForwardBackward(*model, false);
    torch::optim::AdamW(model->parameters(),
                        torch::optim::AdamWOptions(kLearningRate).weight_decay(1e-5))
        .step();
  }
  const auto a = fast->named_parameters(true), b = reference->named_parameters(true);
  for (size_t i = 0; i < a.size(); ++i) {
    // Adam's first step moves each weight by ≈ lr·sign(grad). Where the gradient is rounding
    // noise (the keys' bias: softmax ignores a constant added to every score) the sign is the
    // noise's, so there the paths agree to one step; elsewhere to far less.
    const torch::Tensor g = r.grads[i].abs();
    const torch::Tensor real = g > 1e-3 * g.max();
    const torch::Tensor difference = (a[i].value() - b[i].value()).abs();
    EXPECT_LT(MaxAbs(difference.masked_select(real)), 1e-5) << a[i].key();
    EXPECT_LE(MaxAbs(difference), 2.01 * kLearningRate) << a[i].key();
  }
}

TEST_F(FastDiTTest, Bf16ComputeStaysCloseToTheReferenceFloat32) {
  auto fast = Build(Kernels::kFast);
  auto reference = Build(Kernels::kReference);
  const Pass f = ForwardBackward(*fast, true), r = ForwardBackward(*reference, false);
  // bfloat16 keeps 8 bits of mantissa: a few percent of float32, and not float32 itself.
  EXPECT_GT(RelativeError(f.output, r.output), 1e-4);
  EXPECT_LT(RelativeError(f.output, r.output), 0.05);
  EXPECT_LT(RelativeError(f.x_grad, r.x_grad), 0.08);
  const auto names = reference->named_parameters(true);
  for (size_t i = 0; i < r.grads.size(); ++i) {
    EXPECT_EQ(f.grads[i].scalar_type(), torch::kFloat32) << names[i].key();
    EXPECT_LT(RelativeError(f.grads[i], r.grads[i]), 0.08) << names[i].key();
  }
}

TEST_F(FastDiTTest, TwoThreadsComputeWhatOneThreadComputes) {
  ExpectTwoThreadsComputeWhatOneComputes(*Build(Kernels::kFast), kHorizon, kStateDim);
}

// The GELU kernels against LibTorch's tanh-form GELU and its autograd gradient, across both
// saturations (tanh = ±1 in float beyond |x| ≈ 5) and around zero.
TEST_F(FastDiTTest, TheGeluKernelsMatchLibTorch) {
  torch::Tensor x = torch::linspace(-30, 30, 60001).requires_grad_(true);
  const torch::Tensor grad = torch::linspace(-1, 1, 60001);
  torch::Tensor expected = torch::gelu(x, "tanh");
  expected.backward(grad);
  const torch::Tensor input = x.detach();
  torch::Tensor out = torch::empty_like(input), grad_x = torch::empty_like(input);
  fast::GeluTanhForward(input.data_ptr<float>(), out.data_ptr<float>(), input.numel());
  fast::GeluTanhBackward(grad.data_ptr<float>(), input.data_ptr<float>(), grad_x.data_ptr<float>(),
                         input.numel());
  // A few float32 ulps of each value's own scale (and of 1e-6 near zero).
  const auto within = [](const torch::Tensor& a, const torch::Tensor& b) {
    return ((a - b).abs() <= 4e-6 * b.abs() + 1e-6).all().item<bool>();
  };
  EXPECT_TRUE(within(out, expected.detach()));
  EXPECT_TRUE(within(grad_x, x.grad()));
  EXPECT_EQ(out[0].item<float>(), 0.0f);    // GELU(−30) underflows to −0 or 0
  EXPECT_EQ(out[-1].item<float>(), 30.0f);  // and is x at the other end
}

TEST_F(FastDiTTest, CheckpointsOfEitherPathLoadInTheOther) {
  torch::manual_seed(3);
  std::vector<torch::Tensor> data;
  for (int i = 0; i < 4; ++i) data.push_back(torch::randn({30, kStateDim}).cumsum(0));
  TrainOptions train;
  train.steps = 4;
  train.batch_size = 4;
  train.horizon = kHorizon;
  for (Kernels writer : {Kernels::kFast, Kernels::kReference}) {
    const Kernels reader = writer == Kernels::kFast ? Kernels::kReference : Kernels::kFast;
    auto trainer = Trainer::Create(Build(writer), "config", data, {}, train);
    ASSERT_TRUE(trainer.ok()) << trainer.status();
    for (int i = 0; i < 2; ++i) ASSERT_TRUE((*trainer)->Step().ok());
    absl::StatusOr<std::string> bytes = (*trainer)->SaveCheckpoint();
    ASSERT_TRUE(bytes.ok()) << bytes.status();
    auto resumed = Trainer::Resume(
        *bytes,
        [&](const Checkpoint&) {
          return MakeDenoiser(SmallDiTOptions(reader), kStateDim, kHorizon);
        },
        data);
    ASSERT_TRUE(resumed.ok()) << resumed.status();
    torch::manual_seed(5);
    const torch::Tensor x = torch::randn({2, kHorizon, kStateDim});
    const torch::Tensor t = torch::tensor({10.0f, 500.0f});
    torch::NoGradGuard no_grad;
    const torch::Tensor expected = (*trainer)->model()->forward(x, t);
    ASSERT_GT(MaxAbs(expected), 0.1);
    EXPECT_LT(RelativeError((*resumed)->model()->forward(x, t), expected), 2e-5);
  }
}

}  // namespace
}  // namespace stitchlab::planner
