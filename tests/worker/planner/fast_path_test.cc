// The fast path (worker/planner/fast/) against the reference modules it must reproduce: same
// weights from the same seed, outputs, gradients and one AdamW step within stated tolerances,
// for every padding mode, with and without Fourier features and positional encodings, in
// float32 and under BF16 compute; checkpoints of either path load in the other. Eq-Net and
// U-Net.
#include <memory>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "gtest/gtest.h"
#include "testing/path_comparison.h"
#include "worker/planner/diffusion/diffusion.h"
#include "worker/planner/fast/fast_eqnet.h"
#include "worker/planner/fast/fast_unet.h"
#include "worker/planner/models/model_factory.h"
#include "worker/planner/torch.h"
#include "worker/planner/train/trainer.h"

namespace stitchlab::planner {
namespace {

using testing::ExpectInferenceFollowsParametersChangedInPlace;
using testing::ExpectStepsAfterStepsMatch;
using testing::ExpectTwoThreadsComputeWhatOneComputes;
using testing::ForwardBackward;
using testing::MaxAbs;
using testing::Pass;
using testing::RelativeError;

constexpr int64_t kStateDim = 2, kHorizon = 24, kBatch = 3;

ModelOptions EqNetOptionsFor(Padding padding, PositionalEncoding encoding, int64_t fourier,
                             Kernels kernels) {
  ModelOptions options;
  options.eqnet.channels = 16;
  options.eqnet.depth = 3;
  options.eqnet.kernel_expansion_rate = 2;  // kernels 3, 3, 5, 5, 5
  options.eqnet.padding = padding;
  options.eqnet.positional_encoding = encoding;
  options.eqnet.fourier_features = fourier;
  options.time_embedding_dim = 8;
  options.kernels = kernels;
  return options;
}

std::shared_ptr<DenoiserImpl> Build(const ModelOptions& options) {
  torch::manual_seed(7);
  absl::StatusOr<std::shared_ptr<DenoiserImpl>> model = MakeDenoiser(options, kStateDim, kHorizon);
  EXPECT_TRUE(model.ok()) << model.status();
  return model.ok() ? *model : nullptr;
}

// The fixed-input pass of path_comparison.h at this file's sizes.
Pass ForwardBackward(DenoiserImpl& model, bool bf16) {
  return ForwardBackward(model, bf16, kHorizon, kStateDim);
}

using Case = std::tuple<Padding, PositionalEncoding, int64_t>;

class FastEqNetTest : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override { torch::set_num_threads(1); }
  ModelOptions Options(Kernels kernels) const {
    const auto& [padding, encoding, fourier] = GetParam();
    return EqNetOptionsFor(padding, encoding, fourier, kernels);
  }
};

TEST_P(FastEqNetTest, BuildsTheSameParametersAsTheReference) {
  auto fast = Build(Options(Kernels::kFast));
  auto reference = Build(Options(Kernels::kReference));
  ASSERT_NE(dynamic_cast<FastEqNetImpl*>(fast.get()), nullptr);
  ASSERT_EQ(dynamic_cast<FastEqNetImpl*>(reference.get()), nullptr);
  const auto a = fast->named_parameters(true), b = reference->named_parameters(true);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].key(), b[i].key());
    EXPECT_TRUE(torch::equal(a[i].value(), b[i].value())) << a[i].key();
  }
}

// Float32 with another summation order: outputs and input gradients agree to a few ulps of the
// values' scale, parameter gradients to a few more. Returns the fast pass.
Pass ExpectFloat32MatchesTheReference(DenoiserImpl& fast, DenoiserImpl& reference) {
  const Pass f = ForwardBackward(fast, false), r = ForwardBackward(reference, false);
  EXPECT_LT(RelativeError(f.output, r.output), 2e-5);
  EXPECT_LT(RelativeError(f.x_grad, r.x_grad), 2e-5);
  const auto names = reference.named_parameters(true);
  for (size_t i = 0; i < r.grads.size(); ++i) {
    EXPECT_LT(RelativeError(f.grads[i], r.grads[i]), 5e-5) << names[i].key();
  }
  return f;
}

TEST_P(FastEqNetTest, Float32OutputsAndGradientsMatchTheReference) {
  auto fast = Build(Options(Kernels::kFast));
  auto reference = Build(Options(Kernels::kReference));
  const Pass f = ExpectFloat32MatchesTheReference(*fast, *reference);
  // Inference (no autograd, no saved buffers) gives the training forward's output exactly.
  torch::manual_seed(11);
  const torch::Tensor x = torch::randn({kBatch, kHorizon, kStateDim});
  torch::InferenceMode inference;
  EXPECT_TRUE(torch::equal(fast->forward(x, torch::tensor({3.0f, 250.0f, 999.0f})), f.output));
}

TEST_P(FastEqNetTest, OneAdamWStepMatchesTheReference) {
  auto fast = Build(Options(Kernels::kFast));
  auto reference = Build(Options(Kernels::kReference));
  std::vector<std::unique_ptr<torch::optim::AdamW>> optimizers;
  for (auto* model : {fast.get(), reference.get()}) {
    ForwardBackward(*model, false);
    optimizers.push_back(std::make_unique<torch::optim::AdamW>(
        model->parameters(), torch::optim::AdamWOptions(1e-3).weight_decay(1e-5)));
    optimizers.back()->step();
  }
  const auto a = fast->named_parameters(true), b = reference->named_parameters(true);
  for (size_t i = 0; i < a.size(); ++i) {
    // Adam's first step moves each weight by ≈ lr·sign(grad): the paths agree wherever the
    // gradient is not ~0, and everywhere to well under one step.
    EXPECT_LT(MaxAbs(a[i].value() - b[i].value()), 1e-4) << a[i].key();
  }
}

TEST_P(FastEqNetTest, Bf16ComputeStaysCloseToTheReferenceFloat32) {
  auto fast = Build(Options(Kernels::kFast));
  auto reference = Build(Options(Kernels::kReference));
  const Pass f = ForwardBackward(*fast, true), r = ForwardBackward(*reference, false),
             rb = ForwardBackward(*reference, true);
  // bfloat16 keeps 8 bits of mantissa; both BF16 paths stay within a few percent of float32.
  EXPECT_LT(RelativeError(f.output, r.output), 0.05);
  EXPECT_LT(RelativeError(rb.output, r.output), 0.05);
  EXPECT_LT(RelativeError(f.x_grad, r.x_grad), 0.08);
}

INSTANTIATE_TEST_SUITE_P(
    PaddingEncodingFourier, FastEqNetTest,
    ::testing::Values(Case{Padding::kReplicate, PositionalEncoding::kNone, 0},
                      Case{Padding::kReplicate, PositionalEncoding::kNone, 3},
                      Case{Padding::kCircular, PositionalEncoding::kNone, 0},
                      Case{Padding::kZeros, PositionalEncoding::kNone, 2},
                      Case{Padding::kReplicate, PositionalEncoding::kReleased, 0},
                      Case{Padding::kCircular, PositionalEncoding::kStandard, 1}));

// The fused passes unroll their rows at the study's channel counts (64, 128, 256); the cases
// above run the general loop (16 channels). Both forms compute what the reference computes.
TEST(FastPathTest, UnrolledChannelCountsMatchTheReference) {
  torch::set_num_threads(1);
  for (const int64_t channels : {64, 128}) {
    SCOPED_TRACE(channels);
    ModelOptions options =
        EqNetOptionsFor(Padding::kReplicate, PositionalEncoding::kNone, 2, Kernels::kFast);
    options.eqnet.channels = channels;
    options.eqnet.depth = 1;
    auto fast = Build(options);
    options.kernels = Kernels::kReference;
    auto reference = Build(options);
    ExpectFloat32MatchesTheReference(*fast, *reference);
  }
}

TEST(FastPathTest, TwoThreadsComputeWhatOneThreadComputes) {
  ExpectTwoThreadsComputeWhatOneComputes(
      *Build(EqNetOptionsFor(Padding::kReplicate, PositionalEncoding::kNone, 2, Kernels::kFast)),
      kHorizon, kStateDim);
}

// Two same-shaped fast Eq-Nets trained side by side in one process (`stitchlab-worker --slots`)
// share oneDNN primitives only within a thread: each computes exactly what it computes alone.
TEST(FastPathTest, SameShapedModelsSideBySideComputeWhatEachComputesAlone) {
  ModelOptions options =
      EqNetOptionsFor(Padding::kReplicate, PositionalEncoding::kNone, 0, Kernels::kFast);
  options.eqnet.channels = 64;
  constexpr int64_t kHorizon64 = 64, kBatch16 = 16, kSteps = 60;
  // kSteps forward/backward passes on inputs from the model's own generator, gradients summed
  // over all of them: a pass that another thread disturbed shows in the sums.
  const auto train = [&](uint64_t seed) {
    torch::set_num_threads(1);
    std::shared_ptr<DenoiserImpl> model = *MakeSeededDenoiser(options, kStateDim, kHorizon64, seed);
    torch::Generator generator = MakeGenerator(seed);
    std::vector<torch::Tensor> grads;
    model->zero_grad();
    for (int step = 0; step < kSteps; ++step) {
      const torch::Tensor x =
          torch::randn({kBatch16, kHorizon64, kStateDim}, generator, torch::kFloat32);
      const torch::Tensor t = torch::rand({kBatch16}, generator, torch::kFloat32) * 999;
      model->forward(x, t).square().sum().backward();
    }
    for (const torch::Tensor& p : model->parameters()) grads.push_back(p.grad().clone());
    return grads;
  };
  const std::vector<torch::Tensor> alone_a = train(1), alone_b = train(2);
  std::vector<torch::Tensor> side_a, side_b;
  std::thread other([&] { side_b = train(2); });
  side_a = train(1);
  other.join();
  ASSERT_EQ(side_a.size(), alone_a.size());
  for (size_t i = 0; i < alone_a.size(); ++i) {
    EXPECT_TRUE(torch::equal(side_a[i], alone_a[i])) << "parameter " << i;
    EXPECT_TRUE(torch::equal(side_b[i], alone_b[i])) << "parameter " << i;
  }
}

ModelOptions UNetOptionsFor(int64_t fourier, Kernels kernels) {
  ModelOptions options;
  options.architecture = Architecture::kUNet;
  options.unet.model_dim = 8;
  options.unet.dim_mults = {1, 2, 3};  // widths 8, 16, 24: GroupNorm groups 2, 4, 6
  options.unet.fourier_features = fourier;
  options.time_embedding_dim = 8;
  options.kernels = kernels;
  return options;
}

class FastUNetTest : public ::testing::TestWithParam<int64_t> {
 protected:
  void SetUp() override { torch::set_num_threads(1); }
};

TEST_P(FastUNetTest, MatchesTheReferenceInFloat32AndStaysCloseUnderBf16) {
  auto fast = Build(UNetOptionsFor(GetParam(), Kernels::kFast));
  auto reference = Build(UNetOptionsFor(GetParam(), Kernels::kReference));
  ASSERT_NE(dynamic_cast<FastUNetImpl*>(fast.get()), nullptr);
  ASSERT_EQ(dynamic_cast<FastUNetImpl*>(reference.get()), nullptr);
  const auto a = fast->named_parameters(true), b = reference->named_parameters(true);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].key(), b[i].key());
    EXPECT_TRUE(torch::equal(a[i].value(), b[i].value())) << a[i].key();
  }
  const Pass f = ForwardBackward(*fast, false), r = ForwardBackward(*reference, false);
  EXPECT_LT(RelativeError(f.output, r.output), 2e-5);
  EXPECT_LT(RelativeError(f.x_grad, r.x_grad), 2e-5);
  for (size_t i = 0; i < r.grads.size(); ++i) {
    EXPECT_LT(RelativeError(f.grads[i], r.grads[i]), 5e-5) << b[i].key();
  }
  const Pass fb = ForwardBackward(*fast, true);
  EXPECT_LT(RelativeError(fb.output, r.output), 0.05);
  EXPECT_LT(RelativeError(fb.x_grad, r.x_grad), 0.08);
}

INSTANTIATE_TEST_SUITE_P(Fourier, FastUNetTest, ::testing::Values(0, 2));

TEST_P(FastUNetTest, TwoThreadsComputeWhatOneThreadComputes) {
  ExpectTwoThreadsComputeWhatOneComputes(*Build(UNetOptionsFor(GetParam(), Kernels::kFast)),
                                         kHorizon, kStateDim);
}

// Training steps one after the other: each step's forward must read the weights the last step
// left, the upsampling phases included (made anew at every forward under grad mode, where a
// fresh tensor may take the storage of the last step's). The steps update the parameters in
// place, as the trainer's fused update does, bumping their versions (torch::optim::SGD writes
// through .data(), which the version counters that tell the packed weights do not see).
TEST_P(FastUNetTest, StepsAfterStepsMatchTheReference) {
  ExpectStepsAfterStepsMatch(*Build(UNetOptionsFor(GetParam(), Kernels::kFast)),
                             *Build(UNetOptionsFor(GetParam(), Kernels::kReference)),
                             [](DenoiserImpl& model) { return ForwardBackward(model, false); });
}

// Without grad mode the fast U-Net keeps the weights it derives from its parameters (the
// upsampling phases, the joint time projection) and the packed convolution weights: each must
// follow a change of the parameters, as sampling with EMA weights loaded in place makes.
TEST_P(FastUNetTest, InferenceFollowsParametersChangedInPlace) {
  auto fast = Build(UNetOptionsFor(GetParam(), Kernels::kFast));
  auto reference = Build(UNetOptionsFor(GetParam(), Kernels::kReference));
  torch::manual_seed(5);
  const torch::Tensor x = torch::randn({kBatch, kHorizon, kStateDim});
  const torch::Tensor t = torch::tensor({3.0f, 250.0f, 999.0f});
  ExpectInferenceFollowsParametersChangedInPlace(
      *fast, *reference, [&](DenoiserImpl& model) { return model.forward(x, t); });
}

TEST(FastPathTest, EveryArchitectureHasOne) {
  ModelOptions options;
  EXPECT_TRUE(HasFastPath(options, 2));
  options.architecture = Architecture::kUNet;
  EXPECT_TRUE(HasFastPath(options, 2));
  options.architecture = Architecture::kDiT;
  EXPECT_TRUE(HasFastPath(options, 2));
  options.architecture = Architecture::kChiUNet;
  EXPECT_TRUE(HasFastPath(options, 2));
  // A first block as wide as the network would carry a residual: the reference handles it.
  options.architecture = Architecture::kEqNet;
  options.eqnet.channels = 6;
  options.eqnet.fourier_features = 1;
  EXPECT_FALSE(HasFastPath(options, 2));
}

std::vector<torch::Tensor> Trajectories() {
  torch::manual_seed(3);
  std::vector<torch::Tensor> out;
  for (int i = 0; i < 4; ++i) out.push_back(torch::randn({40, kStateDim}).cumsum(0));
  return out;
}

TEST(FastPathTest, UNetCheckpointsLoadInTheReference) {
  const std::vector<torch::Tensor> data = Trajectories();
  TrainOptions train;
  train.steps = 4;
  train.batch_size = 4;
  train.horizon = kHorizon;
  auto trainer =
      Trainer::Create(Build(UNetOptionsFor(1, Kernels::kFast)), "config", data, {}, train);
  ASSERT_TRUE(trainer.ok()) << trainer.status();
  ASSERT_TRUE((*trainer)->Train().ok());
  absl::StatusOr<std::string> bytes = (*trainer)->SaveCheckpoint();
  ASSERT_TRUE(bytes.ok()) << bytes.status();
  auto resumed = Trainer::Resume(
      *bytes,
      [&](const Checkpoint&) {
        return MakeDenoiser(UNetOptionsFor(1, Kernels::kReference), kStateDim, kHorizon);
      },
      data);
  ASSERT_TRUE(resumed.ok()) << resumed.status();
  torch::manual_seed(5);
  const torch::Tensor x = torch::randn({2, kHorizon, kStateDim});
  const torch::Tensor t = torch::tensor({10.0f, 500.0f});
  torch::NoGradGuard no_grad;
  EXPECT_LT(RelativeError((*resumed)->model()->forward(x, t), (*trainer)->model()->forward(x, t)),
            2e-5);
}

TEST(FastPathTest, CheckpointsOfEitherPathLoadInTheOther) {
  const std::vector<torch::Tensor> data = Trajectories();
  TrainOptions train;
  train.steps = 6;
  train.batch_size = 4;
  train.horizon = kHorizon;
  for (Kernels writer : {Kernels::kFast, Kernels::kReference}) {
    const Kernels reader = writer == Kernels::kFast ? Kernels::kReference : Kernels::kFast;
    const ModelOptions written =
        EqNetOptionsFor(Padding::kReplicate, PositionalEncoding::kNone, 1, writer);
    const ModelOptions read =
        EqNetOptionsFor(Padding::kReplicate, PositionalEncoding::kNone, 1, reader);
    auto trainer = Trainer::Create(Build(written), "config", data, {}, train);
    ASSERT_TRUE(trainer.ok()) << trainer.status();
    for (int i = 0; i < 3; ++i) ASSERT_TRUE((*trainer)->Step().ok());
    absl::StatusOr<std::string> bytes = (*trainer)->SaveCheckpoint();
    ASSERT_TRUE(bytes.ok()) << bytes.status();
    auto resumed = Trainer::Resume(
        *bytes, [&](const Checkpoint&) { return MakeDenoiser(read, kStateDim, kHorizon); }, data);
    ASSERT_TRUE(resumed.ok()) << resumed.status();
    EXPECT_EQ((*resumed)->step(), 3);
    // The reader's network holds the writer's weights: the same output to float tolerance.
    torch::manual_seed(5);
    const torch::Tensor x = torch::randn({2, kHorizon, kStateDim});
    const torch::Tensor t = torch::tensor({10.0f, 500.0f});
    {
      torch::NoGradGuard no_grad;
      EXPECT_LT(
          RelativeError((*resumed)->model()->forward(x, t), (*trainer)->model()->forward(x, t)),
          2e-5);
    }
    const absl::Status trained = (*resumed)->Train();
    EXPECT_TRUE(trained.ok()) << trained;
    EXPECT_EQ((*resumed)->step(), 6);
  }
}

}  // namespace
}  // namespace stitchlab::planner
