// Tests of worker/planner/diffusion: schedules, the training loss, DDPM/DDIM sampling with
// inpainting, and the toy two-mode distribution that both samplers must reproduce.
#include "worker/planner/diffusion/diffusion.h"

#include <cmath>
#include <limits>
#include <memory>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "worker/planner/diffusion/chunked.h"
#include "worker/planner/diffusion/sampler.h"
#include "worker/planner/diffusion/schedule.h"
#include "worker/planner/models/denoiser.h"
#include "worker/planner/models/time_embedding.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {
namespace {

using ::testing::HasSubstr;

constexpr int64_t kHorizon = 8;

// A small MLP denoiser over the flattened trajectory. `time_scale` spreads the network time over
// the sinusoidal embedding's frequencies (t ∈ [0, 1] continuous, k ∈ [0, T) discrete).
class TinyMlp : public DenoiserImpl {
 public:
  TinyMlp(int64_t horizon, int64_t dim, double time_scale) : time_scale_(time_scale) {
    first_ = register_module("first", torch::nn::Linear(horizon * dim + kEmbedding, 128));
    second_ = register_module("second", torch::nn::Linear(128, 128));
    out_ = register_module("out", torch::nn::Linear(128, horizon * dim));
  }
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& t) override {
    const torch::Tensor embedding = SinusoidalEmbedding(t * time_scale_, kEmbedding, false);
    torch::Tensor h = torch::cat({x.reshape({x.size(0), -1}), embedding}, 1);
    h = torch::mish(second_(torch::mish(first_(h))));
    return out_(h).view_as(x);
  }

 private:
  static constexpr int64_t kEmbedding = 32;
  double time_scale_;
  torch::nn::Linear first_{nullptr}, second_{nullptr}, out_{nullptr};
};

std::shared_ptr<TinyMlp> MakeModel(const DiffusionOptions& options) {
  const double scale = options.form == TimeForm::kContinuous ? 10.0 : 1000.0 / options.train_steps;
  return std::make_shared<TinyMlp>(kHorizon, 1, scale);
}

// Constant trajectories at +0.8 with probability 0.3, −0.8 otherwise, plus noise of σ 0.01.
torch::Tensor TwoModeBatch(int64_t batch, torch::Generator& generator) {
  const torch::Tensor up = torch::rand({batch, 1, 1}, generator, torch::kFloat32) < 0.3;
  const torch::Tensor level = torch::where(up, torch::full({1}, 0.8f), torch::full({1}, -0.8f));
  return level + 0.01 * torch::randn({batch, kHorizon, 1}, generator, torch::kFloat32);
}

void TrainToy(const Diffusion& diffusion, TinyMlp& model, int64_t steps) {
  torch::Generator generator = MakeGenerator(7);
  torch::optim::Adam optimizer(model.parameters(), torch::optim::AdamOptions(2e-3));
  for (int64_t step = 0; step < steps; ++step) {
    // Cosine decay: the last steps settle the weights.
    static_cast<torch::optim::AdamOptions&>(optimizer.param_groups()[0].options())
        .lr(1e-3 * (1 + std::cos(M_PI * step / steps)));
    optimizer.zero_grad();
    diffusion.Loss(model, TwoModeBatch(256, generator), {}, generator).backward();
    optimizer.step();
  }
}

// Fraction of samples near +0.8 (trajectory mean within 0.2 of it). Also expects both modes
// to appear and at least 95 % of the samples to be near one of them.
double UpperModeFraction(const torch::Tensor& samples) {
  const torch::Tensor level = samples.mean({1, 2});
  const torch::Tensor near_up = (level - 0.8).abs() < 0.2;
  const torch::Tensor near_down = (level + 0.8).abs() < 0.2;
  const double on_modes = (near_up | near_down).to(torch::kFloat64).mean().item<double>();
  const double up = near_up.to(torch::kFloat64).mean().item<double>();
  EXPECT_GE(on_modes, 0.95) << "samples should sit on one of the two modes";
  EXPECT_GT(near_up.sum().item<int64_t>(), 0);
  EXPECT_GT(near_down.sum().item<int64_t>(), 0);
  return up;
}

class DiffusionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::set_num_threads(1);
    torch::manual_seed(0);
  }
};

TEST_F(DiffusionTest, CosineScheduleMatchesClosedForm) {
  const double s = 0.008;
  const double expected =
      std::cos(M_PI / 2 * (0.5 + s) / (1 + s)) / std::cos(M_PI / 2 * s / (1 + s));
  EXPECT_NEAR(Alpha(Schedule::kCosine, 0.5), expected, 1e-12);
  EXPECT_NEAR(Alpha(Schedule::kCosine, 0.5), 0.7027400589411691, 1e-12);
  EXPECT_NEAR(Sigma(Schedule::kCosine, 0.5), 0.7114467018402448, 1e-12);
  EXPECT_DOUBLE_EQ(Alpha(Schedule::kCosine, 0.0), 1.0);
  // Clipped at 0.9946: later times share its level, and σ stays below 1.
  EXPECT_EQ(Alpha(Schedule::kCosine, 1.0), Alpha(Schedule::kCosine, 0.9946));
  EXPECT_GT(Alpha(Schedule::kCosine, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(MaxTime(Schedule::kCosine), 0.9946);
}

TEST_F(DiffusionTest, LinearScheduleMatchesVpSde) {
  const double expected = std::exp(-(0.1 * 1.0 + (20.0 - 0.1) * 1.0 / 2) / 2);
  EXPECT_NEAR(Alpha(Schedule::kLinear, 1.0), expected, 1e-15);
  EXPECT_NEAR(Alpha(Schedule::kLinear, 1.0), 0.006571586494929619, 1e-15);
  const double t = 0.3;
  EXPECT_NEAR(Alpha(Schedule::kLinear, t), std::exp(-(0.1 * t + 19.9 * t * t / 2) / 2), 1e-15);
  EXPECT_DOUBLE_EQ(MaxTime(Schedule::kLinear), 1.0);
}

TEST_F(DiffusionTest, SchedulesPreserveVarianceAndDecrease) {
  for (Schedule schedule : {Schedule::kCosine, Schedule::kLinear}) {
    double previous = 1.0 + 1e-9;
    for (int i = 0; i <= 1000; ++i) {
      const double t = i / 1000.0;
      const double alpha = Alpha(schedule, t), sigma = Sigma(schedule, t);
      EXPECT_NEAR(alpha * alpha + sigma * sigma, 1.0, 1e-12);
      EXPECT_LE(alpha, previous) << "t " << t;
      if (t <= 0.99) {
        EXPECT_LT(alpha, previous) << "t " << t;
      }
      previous = alpha;
    }
    const torch::Tensor times = torch::linspace(0, 1, 11, torch::kFloat64);
    const torch::Tensor alphas = Alpha(schedule, times);
    for (int i = 0; i <= 10; ++i) {
      EXPECT_NEAR(alphas[i].item<double>(), Alpha(schedule, i / 10.0), 1e-12);
    }
  }
  EXPECT_DOUBLE_EQ(DiscreteTime(0, 100), 1e-3);
  EXPECT_DOUBLE_EQ(DiscreteTime(99, 100), 1.0);
}

TEST_F(DiffusionTest, NoiseAndCleanConversionsInvert) {
  const torch::Tensor x0 = torch::randn({4, kHorizon, 2});
  const torch::Tensor eps = torch::randn({4, kHorizon, 2});
  const torch::Tensor alpha = torch::scalar_tensor(0.6, torch::kFloat64);
  const torch::Tensor sigma = torch::scalar_tensor(0.8, torch::kFloat64);
  const torch::Tensor x_t = alpha * x0 + sigma * eps;
  EXPECT_TRUE(torch::allclose(Diffusion::CleanFromNoise(x_t, alpha, sigma, eps), x0, 1e-5, 1e-5));
  EXPECT_TRUE(torch::allclose(Diffusion::NoiseFromClean(x_t, alpha, sigma, x0), eps, 1e-5, 1e-5));
}

TEST_F(DiffusionTest, MaskedEntriesAreCleanAndOutOfTheLoss) {
  for (TimeForm form : {TimeForm::kContinuous, TimeForm::kDiscrete}) {
    Diffusion diffusion = *Diffusion::Create({.form = form});
    const torch::Tensor x0 = torch::randn({16, kHorizon, 2});
    torch::Tensor mask = torch::zeros({1, kHorizon, 2}, torch::kBool);
    mask.slice(1, 0, 2).fill_(true);
    torch::Generator generator = MakeGenerator(3);
    const NoisedBatch batch = diffusion.AddNoise(x0, mask, generator);
    EXPECT_TRUE(torch::equal(batch.x_t.slice(1, 0, 2), x0.slice(1, 0, 2)));
    EXPECT_FALSE(torch::equal(batch.x_t.slice(1, 2), x0.slice(1, 2)));
    // A model that is wildly wrong only on the masked entries has the loss of one that is not.
    struct Output : DenoiserImpl {
      explicit Output(torch::Tensor bias) : bias(std::move(bias)) {}
      torch::Tensor forward(const torch::Tensor& x, const torch::Tensor&) override {
        return torch::zeros_like(x) + bias;
      }
      torch::Tensor bias;
    };
    Output plain(torch::zeros({1, kHorizon, 2}));
    Output wrong(mask.to(torch::kFloat32) * 1000);
    torch::Generator g1 = MakeGenerator(5), g2 = MakeGenerator(5);
    const double expected = diffusion.Loss(plain, x0, mask, g1).item<double>();
    EXPECT_DOUBLE_EQ(diffusion.Loss(wrong, x0, mask, g2).item<double>(), expected);
    // The noise target has unit variance: the zero model's loss is about 1.
    EXPECT_NEAR(expected, 1.0, 0.2);
  }
}

TEST_F(DiffusionTest, ContinuousNetworkTimeIsScaledTime) {
  for (double scale : {1.0, kDefaultTimeScale, 250.0}) {
    Diffusion diffusion = *Diffusion::Create({.time_scale = scale});
    EXPECT_DOUBLE_EQ(diffusion.MinNetworkTime(), kMinTime * scale);
    EXPECT_DOUBLE_EQ(diffusion.MaxNetworkTime(), kCosineMaxTime * scale);
    // The level of network time s is that of t = s / scale, whatever the scale.
    const NoiseLevel level = diffusion.Level(0.3 * scale);
    EXPECT_DOUBLE_EQ(level.network_time, 0.3 * scale);
    EXPECT_NEAR(level.alpha, Alpha(Schedule::kCosine, 0.3), 1e-12);
    EXPECT_NEAR(level.sigma, Sigma(Schedule::kCosine, 0.3), 1e-12);
    // Training draws network times in the same range, with α and σ of t = time / scale.
    torch::Generator g = MakeGenerator(3);
    const torch::Tensor x0 = torch::zeros({4096, 1, 1});
    const NoisedBatch batch = diffusion.AddNoise(x0, {}, g);
    EXPECT_GE(batch.network_time.min().item<double>(), kMinTime * scale * (1 - 1e-6));
    EXPECT_LE(batch.network_time.max().item<double>(), kCosineMaxTime * scale * (1 + 1e-6));
    EXPECT_GT(batch.network_time.max().item<double>(), 0.9 * scale);
  }
  for (double bad : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    absl::StatusOr<Diffusion> refused = Diffusion::Create({.time_scale = bad});
    ASSERT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument) << bad;
    EXPECT_THAT(refused.status().message(), HasSubstr("diffusion.time_scale"));
  }
}

TEST_F(DiffusionTest, DiscreteFormRejectsMoreStepsThanTrained) {
  Diffusion discrete = *Diffusion::Create({.form = TimeForm::kDiscrete, .train_steps = 100});
  absl::StatusOr<Sampler> too_many = Sampler::Create(discrete, {.steps = 101});
  ASSERT_EQ(too_many.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(too_many.status().message(), HasSubstr("sampler.steps"));
  EXPECT_THAT(too_many.status().message(), HasSubstr("diffusion.train_steps"));
  // Exactly T steps visit every grid point once, from k = T − 1 down to 0.
  absl::StatusOr<Sampler> all = Sampler::Create(discrete, {.steps = 100});
  ASSERT_TRUE(all.ok()) << all.status();
  for (int64_t level = 1; level <= 100; ++level) {
    EXPECT_EQ(all->levels()[level].network_time, level - 1);
  }
  EXPECT_EQ(Sampler::Create(discrete, {.steps = 0}).status().code(),
            absl::StatusCode::kInvalidArgument);

  Diffusion continuous = *Diffusion::Create({});
  absl::StatusOr<Sampler> many = Sampler::Create(continuous, {.steps = 500, .temperature = 1.0});
  ASSERT_TRUE(many.ok()) << many.status();
  EXPECT_DOUBLE_EQ(many->levels()[1].network_time, kMinTime * kDefaultTimeScale);
  EXPECT_DOUBLE_EQ(many->levels()[500].network_time, kCosineMaxTime * kDefaultTimeScale);
  EXPECT_EQ(many->levels()[0].sigma, 0.0);
  auto model = MakeModel({});
  absl::StatusOr<torch::Tensor> samples = many->Sample(*model, 3, kHorizon, 1);
  ASSERT_TRUE(samples.ok()) << samples.status();
  EXPECT_EQ(samples->sizes(), (std::vector<int64_t>{3, kHorizon, 1}));
  EXPECT_TRUE(torch::isfinite(*samples).all().item<bool>());
}

TEST_F(DiffusionTest, InpaintedEntriesEqualThePriorExactly) {
  Diffusion diffusion = *Diffusion::Create({});
  auto model = MakeModel({});
  torch::Tensor mask = torch::zeros({1, kHorizon, 1}, torch::kBool);
  mask[0][0][0] = true;
  mask[0][kHorizon - 1][0] = true;
  const torch::Tensor prior = torch::randn({5, kHorizon, 1});
  for (SamplerKind kind : {SamplerKind::kDdpm, SamplerKind::kDdim}) {
    Sampler sampler = *Sampler::Create(diffusion, {.kind = kind, .steps = 20, .seed = 11});
    int64_t steps_seen = 0;
    SampleHooks hooks;
    hooks.on_step = [&](const SamplerStep& step) {
      EXPECT_EQ(step.step, steps_seen++);
      EXPECT_TRUE(torch::equal(step.x_next.select(1, 0), prior.select(1, 0)));
      return absl::OkStatus();
    };
    absl::StatusOr<torch::Tensor> x = sampler.Sample(*model, 5, kHorizon, 1, {mask, prior}, hooks);
    ASSERT_TRUE(x.ok()) << x.status();
    EXPECT_EQ(steps_seen, 20);
    EXPECT_TRUE(torch::equal(x->select(1, 0), prior.select(1, 0)));
    EXPECT_TRUE(torch::equal(x->select(1, kHorizon - 1), prior.select(1, kHorizon - 1)));
    EXPECT_FALSE(torch::equal(x->select(1, 3), prior.select(1, 3)));
  }
  Sampler sampler = *Sampler::Create(diffusion, {});
  EXPECT_EQ(sampler.Sample(*model, 5, kHorizon, 1, {mask, torch::zeros({5, 3, 1})}).status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST_F(DiffusionTest, StepGradientsForReceptiveFieldAnalysis) {
  Diffusion diffusion = *Diffusion::Create({});
  auto model = MakeModel({});
  Sampler sampler = *Sampler::Create(diffusion, {.steps = 5, .seed = 2});
  const torch::Tensor plain = *sampler.Sample(*model, 2, kHorizon, 1);
  SampleHooks hooks;
  hooks.gradients = true;
  int64_t calls = 0;
  hooks.on_step = [&](const SamplerStep& step) {
    EXPECT_TRUE(step.x_t.requires_grad());
    const torch::Tensor gradient =
        torch::autograd::grad({step.x_next.select(1, kHorizon / 2).sum()}, {step.x_t})[0];
    EXPECT_EQ(gradient.sizes(), step.x_t.sizes());
    EXPECT_GT(gradient.abs().sum().item<double>(), 0.0);
    ++calls;
    return absl::OkStatus();
  };
  const torch::Tensor traced = *sampler.Sample(*model, 2, kHorizon, 1, {}, hooks);
  EXPECT_EQ(calls, 5);
  EXPECT_FALSE(traced.requires_grad());
  EXPECT_TRUE(torch::allclose(plain, traced, 1e-6, 1e-6)) << "same draws with or without grads";
  // A failing callback stops sampling with its status.
  hooks.on_step = [](const SamplerStep&) { return absl::CancelledError("stop"); };
  EXPECT_EQ(sampler.Sample(*model, 2, kHorizon, 1, {}, hooks).status().code(),
            absl::StatusCode::kCancelled);
}

// The toy distribution: 30 % of trajectories at +0.8, 70 % at −0.8. Tolerance: the sampled
// fraction must be 0.3 ± 0.1 — binomial noise on 400 samples is ±0.023 (1σ), the rest is
// allowance for model error after a short training run.
void ExpectTwoModes(const DiffusionOptions& options, int64_t train_steps, int64_t sample_steps) {
  Diffusion diffusion = *Diffusion::Create(options);
  auto model = MakeModel(options);
  TrainToy(diffusion, *model, train_steps);
  for (SamplerKind kind : {SamplerKind::kDdpm, SamplerKind::kDdim}) {
    SCOPED_TRACE(kind == SamplerKind::kDdpm ? "DDPM" : "DDIM");
    Sampler sampler = *Sampler::Create(
        diffusion, {.kind = kind, .steps = sample_steps, .temperature = 1.0, .seed = 1});
    const torch::Tensor samples = *sampler.Sample(*model, 400, kHorizon, 1);
    EXPECT_NEAR(UpperModeFraction(samples), 0.3, 0.1);
  }
}

TEST_F(DiffusionTest, NoisePredictionLearnsTwoModes) {
  ExpectTwoModes({.prediction = Prediction::kNoise}, 2000, 100);
}

TEST_F(DiffusionTest, CleanPredictionLearnsTwoModesDiscrete) {
  ExpectTwoModes({.schedule = Schedule::kLinear,
                  .form = TimeForm::kDiscrete,
                  .train_steps = 100,
                  .prediction = Prediction::kClean},
                 2000, 100);
}

// CompDiffuser's stitching on a hand-made overlap: chunks of 10 states, all 1, all 3 and all 7,
// overlapping by 4, β = 2: w = (e^(−2i/3) − e^(−2)) / (1 − e^(−2)) = 1, 0.4373, 0.1483, 0.
TEST(BlendChunksTest, OverlapsAreBlendedExponentiallyAndTheRestIsCopied) {
  const torch::Tensor chunks = torch::stack({torch::full({10, 1}, 1.0f), torch::full({10, 1}, 3.0f),
                                             torch::full({10, 1}, 7.0f)})
                                   .unsqueeze(0);  // [1, 3, 10, 1]
  const torch::Tensor plan = BlendChunks(chunks, 4);
  ASSERT_EQ(plan.sizes(), (std::vector<int64_t>{1, 3 * 10 - 2 * 4, 1}));
  const auto w = [](int i) {
    return (std::exp(-2.0 * i / 3) - std::exp(-2.0)) / (1 - std::exp(-2.0));
  };
  std::vector<double> expected(6, 1.0);                                       // chunk 0 alone
  for (int i = 0; i < 4; ++i) expected.push_back(w(i) * 1 + (1 - w(i)) * 3);  // 0 | 1
  expected.insert(expected.end(), 2, 3.0);                                    // chunk 1 alone
  for (int i = 0; i < 4; ++i) expected.push_back(w(i) * 3 + (1 - w(i)) * 7);  // 1 | 2
  expected.insert(expected.end(), 6, 7.0);                                    // chunk 2 alone
  ASSERT_EQ(plan.size(1), static_cast<int64_t>(expected.size()));
  for (size_t j = 0; j < expected.size(); ++j) {
    EXPECT_NEAR(plan[0][j][0].item<double>(), expected[j], 1e-6) << j;
  }
  EXPECT_NEAR(w(1), 0.4373, 1e-4);
  EXPECT_NEAR(w(2), 0.1483, 1e-4);
  // Overlap 1: the earlier chunk's state is kept.
  const torch::Tensor single = BlendChunks(chunks, 1);
  EXPECT_EQ(single.size(1), 3 * 10 - 2);
  EXPECT_EQ(single[0][9][0].item<float>(), 1.0f);
  EXPECT_EQ(single[0][10][0].item<float>(), 3.0f);
}

// A chunk network's training conditions: the window's own first and last n states, or with the
// given probability per side its endpoint state repeated (what a plan's outer chunks read).
TEST(NeighbourConditionsTest, SidesAreTheWindowsOwnEndsOrItsEndpointsRepeated) {
  const torch::Tensor x0 = torch::randn({200, 10, 2});
  torch::Generator generator = MakeGenerator(3);
  const torch::Tensor own = NeighbourConditions(x0, 3, DrawEndpointSides(200, 0.0, generator));
  ASSERT_EQ(own.sizes(), (std::vector<int64_t>{200, 6, 2}));
  EXPECT_TRUE(torch::equal(own.slice(1, 0, 3), x0.slice(1, 0, 3)));
  EXPECT_TRUE(torch::equal(own.slice(1, 3), x0.slice(1, 7)));
  const torch::Tensor ends = NeighbourConditions(x0, 3, DrawEndpointSides(200, 1.0, generator));
  EXPECT_TRUE(torch::equal(ends.slice(1, 0, 3), x0.slice(1, 0, 1).expand({200, 3, 2})));
  EXPECT_TRUE(torch::equal(ends.slice(1, 3), x0.slice(1, 9).expand({200, 3, 2})));
  const torch::Tensor half = NeighbourConditions(x0, 3, DrawEndpointSides(200, 0.5, generator));
  int repeated_first = 0, repeated_last = 0;
  for (int64_t b = 0; b < 200; ++b) {
    const bool first = torch::equal(half[b].slice(0, 0, 3), ends[b].slice(0, 0, 3));
    const bool last = torch::equal(half[b].slice(0, 3), ends[b].slice(0, 3));
    EXPECT_TRUE(first || torch::equal(half[b].slice(0, 0, 3), own[b].slice(0, 0, 3))) << b;
    EXPECT_TRUE(last || torch::equal(half[b].slice(0, 3), own[b].slice(0, 3))) << b;
    repeated_first += first;
    repeated_last += last;
  }
  // Binomial(200, 0.5): within ±5 standard deviations.
  EXPECT_NEAR(repeated_first, 100, 36);
  EXPECT_NEAR(repeated_last, 100, 36);
  EXPECT_NE(repeated_first, repeated_last);  // the sides are drawn apart (seeded: 3)
}

// A chunk network of overlap 3 that records what it is given and predicts zeros.
struct Probe : DenoiserImpl {
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor&) override {
    ADD_FAILURE() << "a chunk network is trained through ConditionedForward";
    return torch::zeros_like(x);
  }
  torch::Tensor ConditionedForward(const torch::Tensor& x, const torch::Tensor& t,
                                   const torch::Tensor& neighbours) override {
    seen_x = x;
    seen_t = t;
    seen_neighbours = neighbours;
    return torch::zeros_like(x);
  }
  int64_t neighbour_overlap() const override { return 3; }
  torch::Tensor seen_x, seen_t, seen_neighbours;
};

// Training a chunk network: its neighbours' overlaps are the window's ends (or its endpoints
// repeated) at x_t's level with noise of their own, never x_t's own noisy ends, which the
// sampler's neighbours (other chunks) never equal.
TEST_F(DiffusionTest, AChunkNetworkTrainsOnNeighboursNoisedApart) {
  Diffusion diffusion = *Diffusion::Create({.form = TimeForm::kDiscrete, .train_steps = 100});
  const torch::Tensor x0 = torch::randn({4000, 10, 2});
  for (double endpoints : {0.0, 1.0}) {
    Probe probe;
    torch::Generator generator = MakeGenerator(11);
    diffusion.Loss(probe, x0, {}, generator, {}, {.probability = endpoints});
    ASSERT_EQ(probe.seen_neighbours.sizes(), (std::vector<int64_t>{4000, 6, 2}));
    std::vector<double> alpha, sigma;
    for (int64_t b = 0; b < 4000; ++b) {
      const NoiseLevel level = diffusion.Level(probe.seen_t[b].item<double>());
      alpha.push_back(level.alpha);
      sigma.push_back(level.sigma);
    }
    const torch::Tensor a = torch::tensor(alpha, torch::kFloat32).view({4000, 1, 1});
    const torch::Tensor s = torch::tensor(sigma, torch::kFloat32).view({4000, 1, 1});
    torch::Generator unused = MakeGenerator(0);
    const torch::Tensor clean =
        NeighbourConditions(x0, 3, DrawEndpointSides(4000, endpoints > 0 ? 1.0 : 0.0, unused));
    const torch::Tensor own_noise = (probe.seen_x - a * x0) / s;
    const torch::Tensor neighbour_noise = (probe.seen_neighbours - a * clean) / s;
    // Unit-variance noise, uncorrelated with the chunk's own noise at the same states.
    EXPECT_NEAR(neighbour_noise.std().item<double>(), 1.0, 0.03) << endpoints;
    const torch::Tensor own_ends = torch::cat({own_noise.slice(1, 0, 3), own_noise.slice(1, 7)}, 1);
    EXPECT_LT(std::abs((neighbour_noise * own_ends).mean().item<double>()), 0.03) << endpoints;
  }
}

// train.inpaint_endpoint_conditions: a side drawn endpoint-conditioned also has its endpoint
// state given clean in x_t and left out of the loss; slices of the batch (data-parallel shares)
// still sum to the batch's loss though each window keeps a different number of states.
TEST_F(DiffusionTest, InpaintedEndpointConditionsAreGivenCleanAndLeftOutOfTheLoss) {
  Diffusion diffusion =
      *Diffusion::Create({.form = TimeForm::kContinuous, .prediction = Prediction::kClean});
  // Zero predictions of a clean target: the loss is the mean of x0² over the kept entries, 1
  // inside the windows and 10,000 at their ends.
  torch::Tensor x0 = torch::ones({64, 10, 2});
  x0.select(1, 0).fill_(100);
  x0.select(1, 9).fill_(-100);
  Probe probe;
  torch::Generator generator = MakeGenerator(5);
  const torch::Tensor all =
      diffusion.Loss(probe, x0, {}, generator, {}, {.probability = 1.0, .inpaint = true});
  EXPECT_FLOAT_EQ(all.item<float>(), 1.0f);
  EXPECT_TRUE(torch::equal(probe.seen_x.select(1, 0), x0.select(1, 0)));
  EXPECT_TRUE(torch::equal(probe.seen_x.select(1, 9), x0.select(1, 9)));
  EXPECT_FALSE(torch::equal(probe.seen_x.select(1, 4), x0.select(1, 4)));
  // Without inpainting every state is noised and counted.
  const torch::Tensor noised = diffusion.Loss(probe, x0, {}, generator, {}, {.probability = 1.0});
  EXPECT_NEAR(noised.item<double>(), (8 + 2 * 10000.0) / 10, 1e-2);
  // Half the sides inpainted: each window's ends count where they were noised.
  const LossTerms half =
      diffusion.DrawLossTerms(x0, {}, generator, {}, {.probability = 0.5, .inpaint = true}, 3);
  const torch::Tensor clean_first = half.mask.select(1, 0).select(1, 0);
  const torch::Tensor clean_last = half.mask.select(1, 9).select(1, 0);
  EXPECT_GT(clean_first.sum().item<int64_t>(), 10);
  EXPECT_LT(clean_first.sum().item<int64_t>(), 54);
  const double kept = 64 * 20 - 2 * (clean_first.sum() + clean_last.sum()).item<double>();
  const double expected =
      (64 * 8 * 2 + 2 * 10000.0 * (128 - (clean_first.sum() + clean_last.sum()).item<double>())) /
      kept;
  const double whole = Diffusion::LossOf(probe, half).item<double>();
  EXPECT_NEAR(whole, expected, 1e-3 * expected);
  double shares = 0;
  for (int64_t begin : {0, 16, 40}) {
    const int64_t end = begin == 0 ? 16 : begin == 16 ? 40 : 64;
    shares += Diffusion::LossOf(probe, half.Slice(begin, end)).item<double>() * (end - begin) / 64;
  }
  EXPECT_NEAR(shares, whole, 1e-5 * whole);
}

}  // namespace
}  // namespace stitchlab::planner
