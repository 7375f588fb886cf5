#include <atomic>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "testing/planner_models.h"
#include "worker/planner/models/model_factory.h"
#include "worker/planner/precision.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {
namespace {

using ::testing::HasSubstr;

using testing::Make;
using testing::SmallDiTOptions;
using ModelsTest = testing::PlannerModelTest;

ModelOptions SmallEqNet(Padding padding, PositionalEncoding encoding = PositionalEncoding::kNone) {
  ModelOptions options;
  options.eqnet.channels = 32;
  options.eqnet.depth = 4;
  options.eqnet.kernel_expansion_rate = 2;  // kernels 3, 3, 5, 5, 7, 7: RF 1 + 2·24 = 49.
  options.eqnet.padding = padding;
  options.eqnet.positional_encoding = encoding;
  options.time_embedding_dim = 16;
  return options;
}

ModelOptions SmallUNet() {
  ModelOptions options;
  options.architecture = Architecture::kUNet;
  options.unet.model_dim = 16;
  options.time_embedding_dim = 16;
  return options;
}

// Moves every zero-initialised adaLN and output layer of a DiT off zero, so its output depends
// on its input.
void PerturbZeroInit(DenoiserImpl& model) {
  torch::NoGradGuard no_grad;
  for (auto& item : model.named_parameters()) {
    if (item.key().find("modulation") != std::string::npos ||
        item.key().find("head") != std::string::npos) {
      item.value().normal_(0.0, 0.1);
    }
  }
}

double MaxAbs(const torch::Tensor& a) { return a.abs().max().item<double>(); }

void ExpectCount(const char* name, const ModelOptions& options, double expected, int64_t exact) {
  std::shared_ptr<DenoiserImpl> model = Make(options, 2, 64);
  ASSERT_NE(model, nullptr);
  const int64_t count = CountParameters(*model);
  std::cout << name << ": " << count << " parameters (paper " << expected << ")\n";
  EXPECT_NEAR(static_cast<double>(count), expected, 0.005 * expected) << name;
  EXPECT_EQ(count, exact) << name;
}

TEST_F(ModelsTest, ParameterCountsMatchThePaper) {
  ModelOptions navigation;  // Eq-Net defaults: 256 / 15 / KER 10, E 64.
  ExpectCount("eqnet 256/15/10", navigation, 8.00e6, 7995868);
  ModelOptions manipulation;
  manipulation.eqnet.channels = 128;
  manipulation.eqnet.depth = 25;
  manipulation.eqnet.kernel_expansion_rate = 5;
  ExpectCount("eqnet 128/25/5", manipulation, 6.39e6, 6384892);
  ModelOptions unet;
  unet.architecture = Architecture::kUNet;
  ExpectCount("unet 64 (1,2,4,8)", unet, 15.78e6, 15783810);
  ModelOptions dit;
  dit.architecture = Architecture::kDiT;
  ExpectCount("dit 256/8 E128", dit, 9.72e6, 9699586);
  dit.dit.heads = 8;
  ExpectCount("dit 256/8 E128 8 heads", dit, 9.72e6, 9699586);
}

TEST_F(ModelsTest, EqNetReceptiveFields) {
  ModelOptions navigation;
  EXPECT_EQ(Make(navigation, 2, 64)->receptive_field(), 97);
  ModelOptions manipulation;
  manipulation.eqnet.channels = 128;
  manipulation.eqnet.depth = 25;
  manipulation.eqnet.kernel_expansion_rate = 5;
  EXPECT_EQ(Make(manipulation, 2, 64)->receptive_field(), 349);
  EXPECT_EQ(Make(SmallEqNet(Padding::kReplicate), 2, 64)->receptive_field(), 49);
  EXPECT_EQ(Make(SmallUNet(), 2, 64)->receptive_field(), 0);
}

TEST_F(ModelsTest, EqNetCircularIsExactlyShiftEquivariant) {
  torch::NoGradGuard no_grad;
  std::shared_ptr<DenoiserImpl> model = Make(SmallEqNet(Padding::kCircular), 2, 64);
  const torch::Tensor x = torch::randn({2, 64, 2});
  const torch::Tensor t = torch::tensor({0.3f, 0.8f});
  const torch::Tensor y = model->forward(x, t);
  ASSERT_GT(MaxAbs(y), 1e-2);
  for (int64_t shift : {1, 5, 17}) {
    const torch::Tensor shifted = model->forward(torch::roll(x, shift, 1), t);
    EXPECT_LT(MaxAbs(shifted - torch::roll(y, shift, 1)), 1e-5) << "shift " << shift;
  }
}

TEST_F(ModelsTest, StateFourierFeaturesAreTheFourierBasisOfEachCoordinate) {
  const torch::Tensor x = torch::tensor({0.5f, -0.25f}).reshape({1, 1, 2});
  EXPECT_TRUE(torch::equal(StateFourierFeatures(x, 0), x));
  const torch::Tensor f = StateFourierFeatures(x, 2).flatten();
  ASSERT_EQ(f.numel(), 2 * (1 + 2 * 2));
  // x, then per coordinate (sin πx, cos πx, sin 2πx, cos 2πx).
  const std::vector<double> expected = {
      0.5, -0.25, 1.0, 0.0, 0.0, -1.0, -std::sqrt(0.5), std::sqrt(0.5), -1.0, 0.0};
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(f[static_cast<int64_t>(i)].item<double>(), expected[i], 1e-6) << "entry " << i;
  }
}

TEST_F(ModelsTest, EqNetWithFourierFeaturesStaysShiftEquivariantAndWidensOnlyItsFirstConv) {
  torch::NoGradGuard no_grad;
  ModelOptions options = SmallEqNet(Padding::kCircular);
  const int64_t plain = CountParameters(*Make(options, 2, 64));
  options.eqnet.fourier_features = 4;
  std::shared_ptr<DenoiserImpl> model = Make(options, 2, 64);
  // The first conv (k 3, 32 outputs) sees 2 + 2·2·4 = 18 channels instead of 2.
  EXPECT_EQ(CountParameters(*model) - plain, (18 - 2) * 32 * 3);
  EXPECT_EQ(model->receptive_field(), 49);
  const torch::Tensor x = torch::randn({2, 64, 2});
  const torch::Tensor t = torch::tensor({0.3f, 0.8f});
  const torch::Tensor y = model->forward(x, t);
  ASSERT_EQ(y.sizes(), x.sizes());
  for (int64_t shift : {1, 9}) {
    const torch::Tensor shifted = model->forward(torch::roll(x, shift, 1), t);
    EXPECT_LT(MaxAbs(shifted - torch::roll(y, shift, 1)), 1e-5) << "shift " << shift;
  }
  options.eqnet.fourier_features = -1;
  absl::StatusOr<std::shared_ptr<DenoiserImpl>> bad = MakeDenoiser(options, 2, 64);
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(std::string(bad.status().message()), HasSubstr("fourier_features -1"));
}

TEST_F(ModelsTest, UNetWithFourierFeaturesWidensOnlyItsFirstBlock) {
  torch::NoGradGuard no_grad;
  ModelOptions options = SmallUNet();
  const int64_t plain = CountParameters(*Make(options, 2, 64));
  options.unet.fourier_features = 4;
  std::shared_ptr<DenoiserImpl> model = Make(options, 2, 64);
  // 18 input channels instead of 2 into the first block's conv (k 5) and 1×1 skip, 16 outputs.
  EXPECT_EQ(CountParameters(*model) - plain, (18 - 2) * 16 * (5 + 1));
  const torch::Tensor x = torch::randn({2, 64, 2});
  EXPECT_EQ(model->forward(x, torch::tensor({0.3f, 0.8f})).sizes(), x.sizes());
}

TEST_F(ModelsTest, DiTWithFourierFeaturesWidensOnlyItsTokenProjection) {
  torch::NoGradGuard no_grad;
  ModelOptions options = SmallDiTOptions(Kernels::kReference);
  const int64_t plain = CountParameters(*Make(options, 2, 64));
  const int64_t d_model = options.dit.d_model;
  options.dit.fourier_features = 4;
  std::shared_ptr<DenoiserImpl> model = Make(options, 2, 64);
  // 18 inputs instead of 2 into the token projection.
  EXPECT_EQ(CountParameters(*model) - plain, (18 - 2) * d_model);
  const torch::Tensor x = torch::randn({2, 64, 2});
  EXPECT_EQ(model->forward(x, torch::tensor({0.3f, 0.8f})).sizes(), x.sizes());
  options.dit.fourier_features = -1;
  absl::StatusOr<std::shared_ptr<DenoiserImpl>> bad = MakeDenoiser(options, 2, 64);
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(std::string(bad.status().message()), HasSubstr("dit: fourier_features -1"));
}

TEST_F(ModelsTest, EqNetReplicateIsShiftEquivariantAwayFromTheEnds) {
  torch::NoGradGuard no_grad;
  std::shared_ptr<DenoiserImpl> model = Make(SmallEqNet(Padding::kReplicate), 2, 64);
  const int64_t radius = (model->receptive_field() - 1) / 2, shift = 5, horizon = 64;
  const torch::Tensor x = torch::randn({2, horizon, 2});
  const torch::Tensor t = torch::tensor({0.3f, 0.8f});
  const torch::Tensor y = model->forward(x, t);
  const torch::Tensor shifted = model->forward(torch::roll(x, shift, 1), t);
  // Output h of the shifted input sees input h − shift ± radius, all unwrapped and unpadded.
  const int64_t begin = shift + radius, end = horizon - radius;
  ASSERT_LT(begin, end);
  const torch::Tensor error = shifted.slice(1, begin, end) - y.slice(1, begin - shift, end - shift);
  EXPECT_LT(MaxAbs(error), 1e-5);
  // Near the ends padding and wrap-around break it.
  EXPECT_GT(MaxAbs(shifted.slice(1, 0, shift) - torch::roll(y, shift, 1).slice(1, 0, shift)), 1e-3);
}

// Shifts x [batch, horizon, dim] by `shift` states without wrap-around: the first states repeat.
torch::Tensor ShiftReplicate(const torch::Tensor& x, int64_t shift) {
  const int64_t horizon = x.size(1);
  return torch::cat({x.slice(1, 0, 1).expand({-1, shift, -1}), x.slice(1, 0, horizon - shift)}, 1);
}

// Max error of out(shifted x)[h] vs out(x)[h − shift] over h in [shift + margin, horizon − margin).
double InteriorShiftError(DenoiserImpl& model, int64_t horizon, int64_t shift, int64_t margin) {
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({2, horizon, 2});
  const torch::Tensor t = torch::tensor({0.3f, 0.8f});
  const torch::Tensor y = model.forward(x, t);
  const torch::Tensor shifted = model.forward(ShiftReplicate(x, shift), t);
  const int64_t begin = shift + margin, end = horizon - margin;
  return MaxAbs(shifted.slice(1, begin, end) - y.slice(1, begin - shift, end - shift));
}

TEST_F(ModelsTest, UNetIsNotShiftEquivariant) {
  std::shared_ptr<DenoiserImpl> unet = Make(SmallUNet(), 2, 64);
  const double error = InteriorShiftError(*unet, 64, 3, /*margin=*/16);
  std::cout << "unet interior shift error " << error << "\n";
  EXPECT_GT(error, 1e-2);
  // The same non-circular shift leaves Eq-Net's interior unchanged: the comparison is fair.
  std::shared_ptr<DenoiserImpl> eqnet = Make(SmallEqNet(Padding::kZeros), 2, 64);
  const int64_t radius = (eqnet->receptive_field() - 1) / 2;
  EXPECT_LT(InteriorShiftError(*eqnet, 64, 3, radius), 1e-5);
}

TEST_F(ModelsTest, DiTIsNotShiftEquivariant) {
  std::shared_ptr<DenoiserImpl> dit = Make(SmallDiTOptions(), 2, 64);
  {
    torch::NoGradGuard no_grad;
    // Zero-initialised output layer: a fresh DiT outputs zeros.
    EXPECT_EQ(MaxAbs(dit->forward(torch::randn({2, 64, 2}), torch::tensor({0.3f, 0.8f}))), 0.0);
  }
  PerturbZeroInit(*dit);
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({2, 64, 2});
  const torch::Tensor t = torch::tensor({0.3f, 0.8f});
  const torch::Tensor y = dit->forward(x, t);
  ASSERT_GT(MaxAbs(y), 1e-2);
  const double error = MaxAbs(dit->forward(torch::roll(x, 5, 1), t) - torch::roll(y, 5, 1));
  std::cout << "dit circular shift error " << error << "\n";
  EXPECT_GT(error, 1e-2);
  EXPECT_GT(InteriorShiftError(*dit, 64, 3, /*margin=*/16), 1e-2);
}

TEST_F(ModelsTest, EqNetGradientVanishesExactlyOutsideTheReceptiveField) {
  ModelOptions options = SmallEqNet(Padding::kReplicate);
  options.eqnet.channels = 16;
  std::shared_ptr<DenoiserImpl> model = Make(options, 2, 64);
  const int64_t horizon = 64, centre = 32, radius = (model->receptive_field() - 1) / 2;
  ASSERT_EQ(radius, 24);
  torch::Tensor x = torch::randn({1, horizon, 2}).requires_grad_(true);
  model->forward(x, torch::tensor({0.5f})).select(1, centre).sum().backward();
  const torch::Tensor g = x.grad().abs().sum(std::vector<int64_t>{0, 2});
  for (int64_t j = 0; j < horizon; ++j) {
    const double value = g[j].item<double>();
    if (std::abs(j - centre) > radius) {
      EXPECT_EQ(value, 0.0) << "position " << j;
    } else {
      EXPECT_GT(value, 0.0) << "position " << j;
    }
  }
  std::cout << "gradient at the receptive-field edges " << g[centre - radius].item<double>() << ", "
            << g[centre + radius].item<double>() << "; at the centre " << g[centre].item<double>()
            << "\n";
  EXPECT_GT(g[centre - radius].item<double>(), 0.0);
  EXPECT_GT(g[centre + radius].item<double>(), 0.0);
}

// Jobs side by side in one worker (--slots) build models at once: a seeded model's weights must
// be its seed's, whatever another thread builds meanwhile.
TEST_F(ModelsTest, SeededWeightsDoNotDependOnModelsBuiltAlongside) {
  const auto weights = [](const std::shared_ptr<DenoiserImpl>& model) {
    std::vector<torch::Tensor> flat;
    for (const torch::Tensor& p : model->parameters()) flat.push_back(p.detach().flatten());
    return torch::cat(flat);
  };
  const ModelOptions eqnet = SmallEqNet(Padding::kReplicate);
  const torch::Tensor expected = weights(*MakeSeededDenoiser(eqnet, 2, 64, 3));
  std::atomic<int> differing{0};
  std::thread other([&] {
    for (int i = 0; i < 20; ++i) (void)MakeSeededDenoiser(SmallUNet(), 2, 64, 100 + i);
  });
  for (int i = 0; i < 20; ++i) {
    if (!torch::equal(weights(*MakeSeededDenoiser(eqnet, 2, 64, 3)), expected)) ++differing;
  }
  other.join();
  EXPECT_EQ(differing.load(), 0);
  EXPECT_FALSE(torch::equal(weights(*MakeSeededDenoiser(eqnet, 2, 64, 4)), expected));
}

TEST_F(ModelsTest, OutputShapes) {
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({3, 32, 5});
  const torch::Tensor t = torch::tensor({0.1f, 0.5f, 1.0f});
  ModelOptions unet3 = SmallUNet();
  unet3.unet.dim_mults = {1, 2, 4};
  for (const ModelOptions& options :
       {SmallEqNet(Padding::kReplicate), SmallEqNet(Padding::kCircular), SmallUNet(), unet3,
        SmallDiTOptions()}) {
    std::shared_ptr<DenoiserImpl> model = Make(options, 5, 32);
    EXPECT_EQ(model->forward(x, t).sizes(), x.sizes());
  }
  // The DiT accepts other horizons than the one it precomputed positions for.
  std::shared_ptr<DenoiserImpl> dit = Make(SmallDiTOptions(), 5, 64);
  EXPECT_EQ(dit->forward(x, t).sizes(), x.sizes());
  // Discrete step indices as floats work too.
  std::shared_ptr<DenoiserImpl> eqnet = Make(SmallEqNet(Padding::kZeros), 5, 32);
  EXPECT_EQ(eqnet->forward(x, torch::tensor({0.f, 50.f, 99.f})).sizes(), x.sizes());
}

// Under BF16 compute every architecture runs, returns float32, and stays close to its float32
// output (bfloat16 keeps 8 bits of mantissa); gradients reach every parameter in float32.
TEST_F(ModelsTest, Bf16ComputeMatchesFloat32Closely) {
  const torch::Tensor x = torch::randn({4, 32, 2});
  const torch::Tensor t = torch::tensor({0.1f, 0.4f, 0.7f, 1.0f});
  for (const ModelOptions& options :
       {SmallEqNet(Padding::kReplicate), SmallUNet(), SmallDiTOptions()}) {
    std::shared_ptr<DenoiserImpl> model = Make(options, 2, 32);
    PerturbZeroInit(*model);
    torch::Tensor exact, low;
    {
      torch::NoGradGuard no_grad;
      exact = model->forward(x, t);
    }
    {
      ScopedBf16Compute compute(true);
      low = model->forward(x, t);
    }
    EXPECT_FALSE(at::autocast::is_cpu_enabled());  // the scope ended.
    EXPECT_EQ(low.scalar_type(), torch::kFloat32);
    const double relative = MaxAbs(low - exact) / MaxAbs(exact);
    EXPECT_LT(relative, 0.05) << static_cast<int>(options.architecture);
    EXPECT_GT(relative, 0.0) << "BF16 compute changed nothing";
    low.square().mean().backward();
    for (const auto& item : model->named_parameters()) {
      ASSERT_TRUE(item.value().grad().defined()) << item.key();
      EXPECT_EQ(item.value().grad().scalar_type(), torch::kFloat32) << item.key();
    }
  }
}

TEST_F(ModelsTest, OutputDependsOnTime) {
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({1, 32, 2});
  for (const ModelOptions& options : {SmallEqNet(Padding::kReplicate), SmallUNet()}) {
    std::shared_ptr<DenoiserImpl> model = Make(options, 2, 32);
    EXPECT_GT(
        MaxAbs(model->forward(x, torch::tensor({0.1f})) - model->forward(x, torch::tensor({0.9f}))),
        1e-4);
  }
}

TEST_F(ModelsTest, TimeEmbeddingFieldsOverrideTheArchitectureDefault) {
  ModelOptions options;
  options.architecture = Architecture::kDiT;
  options.dit.d_model = 32;
  options.dit.depth = 1;
  std::shared_ptr<DenoiserImpl> dit = Make(options, 2, 16);
  EXPECT_EQ(dit->named_parameters()["time_first.weight"].size(1), 128);
  options.time_embedding_dim = 24;
  dit = Make(options, 2, 16);
  EXPECT_EQ(dit->named_parameters()["time_first.weight"].size(1), 24);
}

void ExpectInvalid(const ModelOptions& options, int64_t state_dim, int64_t horizon,
                   const std::string& message) {
  absl::StatusOr<std::shared_ptr<DenoiserImpl>> model = MakeDenoiser(options, state_dim, horizon);
  ASSERT_FALSE(model.ok()) << message;
  EXPECT_EQ(model.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(model.status().message()), HasSubstr(message));
}

TEST_F(ModelsTest, MakeDenoiserRejectsBadOptions) {
  ModelOptions unet;
  unet.architecture = Architecture::kUNet;
  ExpectInvalid(unet, 2, 100, "unet: horizon 100 must be divisible by 8");
  unet.unet.model_dim = 20;
  ExpectInvalid(unet, 2, 64, "unet: model_dim 20");
  unet.unet.model_dim = 64;
  unet.unet.kernel_size = 4;
  ExpectInvalid(unet, 2, 64, "unet: kernel_size 4");
  unet.unet.kernel_size = 5;
  unet.unet.dim_mults = {};
  ExpectInvalid(unet, 2, 64, "unet: dim_mults");

  ModelOptions dit;
  dit.architecture = Architecture::kDiT;
  dit.dit.heads = 3;
  ExpectInvalid(dit, 2, 64, "dit: heads 3 must divide d_model 256");
  dit.dit.heads = 4;
  dit.time_embedding_dim = 63;
  ExpectInvalid(dit, 2, 64, "dit: time_embedding_dim 63");

  ModelOptions eqnet;
  eqnet.eqnet.base_kernel = 4;
  ExpectInvalid(eqnet, 2, 64, "eqnet: base_kernel 4");
  eqnet.eqnet.base_kernel = 3;
  eqnet.eqnet.kernel_expansion_rate = 0;
  ExpectInvalid(eqnet, 2, 64, "eqnet: kernel_expansion_rate 0");
  eqnet.eqnet.kernel_expansion_rate = 10;
  eqnet.eqnet.channels = 0;
  ExpectInvalid(eqnet, 2, 64, "eqnet: channels 0");
  eqnet.eqnet.channels = 256;
  ExpectInvalid(eqnet, 0, 64, "model: state_dim 0");
  ExpectInvalid(eqnet, 2, 0, "model: horizon 0");
}

TEST_F(ModelsTest, PositionalEncodingValues) {
  const torch::Tensor released = ReleasedPositionalEncoding(4, 8);
  ASSERT_EQ(released.sizes(), (std::vector<int64_t>{4, 8}));
  EXPECT_EQ(MaxAbs(released[0]), 0.0);
  EXPECT_NEAR(released[1][0].item<double>(), std::sin(1.0), 1e-6);
  EXPECT_NEAR(released[1][1].item<double>(), std::cos(1.0 / std::pow(1000.0, 2.0 / 8)), 1e-6);
  EXPECT_NEAR(released[3][6].item<double>(), std::sin(3.0 / std::pow(1000.0, 12.0 / 8)), 1e-6);
  const torch::Tensor standard = StandardPositionalEncoding(4, 8);
  ASSERT_EQ(standard.sizes(), (std::vector<int64_t>{4, 8}));
  EXPECT_NEAR(standard[0][5].item<double>(), std::sin(5.0), 1e-6);
  EXPECT_NEAR(standard[1][5].item<double>(), std::cos(5.0), 1e-6);
  EXPECT_NEAR(standard[2][5].item<double>(), std::sin(5.0 / std::pow(10000.0, 2.0 / 4)), 1e-6);
  EXPECT_NEAR(standard[3][5].item<double>(), std::cos(5.0 / std::pow(10000.0, 2.0 / 4)), 1e-6);
}

TEST_F(ModelsTest, PositionalEncodingChangesTheOutput) {
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({2, 64, 2});
  const torch::Tensor t = torch::tensor({0.3f, 0.8f});
  std::vector<torch::Tensor> outputs;
  for (PositionalEncoding encoding :
       {PositionalEncoding::kNone, PositionalEncoding::kReleased, PositionalEncoding::kStandard}) {
    torch::manual_seed(7);  // The encodings add no parameters: the weights are identical.
    std::shared_ptr<DenoiserImpl> model = Make(SmallEqNet(Padding::kCircular, encoding), 2, 64);
    outputs.push_back(model->forward(x, t));
    EXPECT_EQ(outputs.back().sizes(), x.sizes());
    if (encoding != PositionalEncoding::kNone) {
      // And the encoding breaks exact shift equivariance.
      EXPECT_GT(MaxAbs(model->forward(torch::roll(x, 5, 1), t) - torch::roll(outputs.back(), 5, 1)),
                1e-3);
    }
  }
  EXPECT_GT(MaxAbs(outputs[1] - outputs[0]), 1e-3);
  EXPECT_GT(MaxAbs(outputs[2] - outputs[0]), 1e-3);
  EXPECT_GT(MaxAbs(outputs[2] - outputs[1]), 1e-3);
}

TEST_F(ModelsTest, EqNetKernelSchedule) {
  EqNetOptions navigation;
  std::vector<int64_t> expected = {3};
  for (int i = 1; i <= 15; ++i) expected.push_back(i < 10 ? 3 : 5);
  expected.push_back(5);
  EXPECT_EQ(EqNetKernels(navigation), expected);
  EqNetOptions manipulation;
  manipulation.depth = 25;
  manipulation.kernel_expansion_rate = 5;
  const std::vector<int64_t> kernels = EqNetKernels(manipulation);
  ASSERT_EQ(kernels.size(), 27u);
  EXPECT_EQ(kernels[4], 3);    // hidden block 4.
  EXPECT_EQ(kernels[5], 5);    // hidden block 5.
  EXPECT_EQ(kernels[25], 13);  // hidden block 25.
  EXPECT_EQ(kernels[26], 13);  // final block.
}

TEST_F(ModelsTest, ChannelLayerNormMatchesTheReleasedFormula) {
  ChannelLayerNorm norm(6);
  {
    torch::NoGradGuard no_grad;
    for (torch::Tensor& p : norm->parameters()) p.normal_();
  }
  const torch::Tensor x = torch::randn({3, 6, 10}) * 3 + 1;
  const torch::Tensor mean = x.mean(1, /*keepdim=*/true);
  const torch::Tensor var = x.var(1, /*unbiased=*/false, /*keepdim=*/true);
  const torch::Tensor gain = norm->named_parameters()["gain"].view({1, 6, 1});
  const torch::Tensor bias = norm->named_parameters()["bias"].view({1, 6, 1});
  const torch::Tensor expected = (x - mean) / (var + 1e-5).sqrt() * gain + bias;
  EXPECT_LT(MaxAbs(norm(x) - expected), 1e-5);
}

TEST_F(ModelsTest, UNetGroupsFollowCleanDiffuser) {
  EXPECT_EQ(UNetGroups(64), 8);
  EXPECT_EQ(UNetGroups(512), 8);
  EXPECT_EQ(UNetGroups(16), 4);
  EXPECT_EQ(UNetGroups(8), 2);
}

}  // namespace
}  // namespace stitchlab::planner
