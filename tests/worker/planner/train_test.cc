// Tests of worker/planner/train: trainer, checkpoints and exact resume.
#include <cmath>
#include <cstring>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "worker/planner/models/denoiser.h"
#include "worker/planner/models/time_embedding.h"
#include "worker/planner/torch.h"
#include "worker/planner/train/checkpoint.h"
#include "worker/planner/train/trainer.h"

namespace stitchlab::planner {
namespace {

using ::testing::HasSubstr;

constexpr int64_t kHorizon = 8;
constexpr int64_t kDim = 2;

// A small MLP denoiser over the flattened trajectory, with a buffer to exercise buffer
// round trips.
class TinyMlp : public DenoiserImpl {
 public:
  TinyMlp() {
    first_ = register_module("first", torch::nn::Linear(kHorizon * kDim + 16, 64));
    out_ = register_module("out", torch::nn::Linear(64, kHorizon * kDim));
    scale_ = register_buffer("scale", torch::full({1}, 10.0f));
  }
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& t) override {
    const torch::Tensor embedding = SinusoidalEmbedding(t * scale_, 16, false);
    const torch::Tensor h = torch::cat({x.reshape({x.size(0), -1}), embedding}, 1);
    return out_(torch::mish(first_(h))).view_as(x);
  }

 private:
  torch::nn::Linear first_{nullptr}, out_{nullptr};
  torch::Tensor scale_;
};

ModelFactory TinyFactory() {
  return [](const Checkpoint& checkpoint) -> absl::StatusOr<std::shared_ptr<DenoiserImpl>> {
    if (checkpoint.model_config != "tiny" || checkpoint.normalizer.dim() != kDim ||
        checkpoint.train.horizon != kHorizon) {
      return absl::InvalidArgumentError("unknown model " + checkpoint.model_config);
    }
    return std::make_shared<TinyMlp>();
  };
}

// Random walks of length 30 … 49 in a [0, 10] × [-3, 3]-ish box.
std::vector<torch::Tensor> Walks(int count) {
  std::vector<torch::Tensor> walks;
  for (int i = 0; i < count; ++i) {
    const torch::Tensor steps = torch::randn({30 + i % 20, kDim}) * torch::tensor({0.3f, 0.1f});
    walks.push_back(steps.cumsum(0) + torch::tensor({5.0f, 0.0f}));
  }
  return walks;
}

TrainOptions SmallOptions(int64_t steps) {
  TrainOptions options;
  options.steps = steps;
  options.batch_size = 16;
  options.learning_rate = 1e-3;
  options.grad_clip = 1.0;
  options.ema_rate = 0.9;
  options.horizon = kHorizon;
  options.skip = 2;
  options.shift_augmentation = true;
  options.fixed_first_states = 1;
  options.seed = 42;
  return options;
}

std::vector<double> RunSteps(Trainer& trainer, int64_t until = -1) {
  std::vector<double> losses;
  while (trainer.step() < (until < 0 ? trainer.options().steps : until)) {
    absl::StatusOr<double> loss = trainer.Step();
    EXPECT_TRUE(loss.ok()) << loss.status();
    losses.push_back(*loss);
  }
  return losses;
}

bool SameTensors(const NamedTensors& a, const NamedTensors& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].first != b[i].first || !torch::equal(a[i].second, b[i].second)) return false;
  }
  return true;
}

uint64_t Fnv1a64(const std::string& bytes) {
  uint64_t hash = 14695981039346656037ull;
  for (const char c : bytes) hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return hash;
}

class TrainTest : public ::testing::Test {
 protected:
  void SetUp() override {
    torch::set_num_threads(1);
    torch::manual_seed(0);
  }
};

// A conditioned network (Diffusion Policy: a history of `history` states, and the goal on
// Maze-GC) that records what it is given.
class ConditionProbe : public DenoiserImpl {
 public:
  ConditionProbe(int64_t history, bool goal) : history_(history), goal_(goal) {
    weight_ = register_parameter("weight", torch::ones({1}));
  }
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor&) override {
    ADD_FAILURE() << "a conditioned network is trained through ConditionedForward";
    return x * weight_;
  }
  torch::Tensor ConditionedForward(const torch::Tensor& x, const torch::Tensor&,
                                   const torch::Tensor& condition) override {
    seen_x = x.detach().clone();
    seen_condition = condition.clone();
    return x * weight_;
  }
  int64_t condition_states() const override { return history_; }
  bool reads_goal() const override { return goal_; }
  torch::Tensor seen_x, seen_condition;

 private:
  int64_t history_;
  bool goal_;
  torch::Tensor weight_;
};

// Trajectory i: states (t, i), t < 20 + 5i, so each one has its own last state (19 + 5i, i).
std::vector<torch::Tensor> NumberedTrajectories() {
  std::vector<torch::Tensor> trajectories;
  for (int i = 0; i < 4; ++i) {
    const int64_t length = 20 + 5 * i;
    trajectories.push_back(
        torch::stack({torch::arange(length, torch::kFloat32), torch::full({length}, float(i))}, 1));
  }
  return trajectories;
}

// Each training window is conditioned on its own demonstration's last state, whichever window
// of it was drawn, and shift augmentation moves the window, not the goal.
TEST_F(TrainTest, AGoalReadingNetworkIsConditionedOnItsWindowsDemonstrationEnd) {
  TrainOptions options = SmallOptions(1);
  options.batch_size = 64;
  options.normalize = false;
  auto probe = std::make_shared<ConditionProbe>(0, true);
  auto trainer = Trainer::Create(probe, "probe", NumberedTrajectories(), {}, options);
  ASSERT_TRUE(trainer.ok()) << trainer.status();
  ASSERT_TRUE((*trainer)->Step().ok());
  ASSERT_EQ(probe->seen_condition.sizes(), (std::vector<int64_t>{64, 1, 2}));
  std::set<int> seen;
  for (int64_t b = 0; b < 64; ++b) {
    // The window's first state is inpainted (given clean), so it names the trajectory.
    const int i = static_cast<int>(probe->seen_x[b][0][1].item<float>());
    seen.insert(i);
    EXPECT_FLOAT_EQ(probe->seen_condition[b][0][0].item<float>(), 19.0f + 5 * i) << b;
    EXPECT_FLOAT_EQ(probe->seen_condition[b][0][1].item<float>(), float(i)) << b;
  }
  EXPECT_EQ(seen.size(), 4u);
}

// At an episode's start closed-loop execution reads the start repeated as the history; the
// windows that begin where a demonstration begins read the same, the goal after it.
TEST_F(TrainTest, AHistoryReachingBeforeADemonstrationsStartRepeatsItsFirstState) {
  TrainOptions options = SmallOptions(1);
  options.batch_size = 64;
  options.normalize = false;
  options.fixed_first_states = 1;  // given clean: the window's first planned state is seen
  options.shift_augmentation = false;
  options.start_windows = 1.0;  // every draw a first window
  auto probe = std::make_shared<ConditionProbe>(3, true);
  auto trainer = Trainer::Create(probe, "probe", NumberedTrajectories(), {}, options);
  ASSERT_TRUE(trainer.ok()) << trainer.status();
  ASSERT_TRUE((*trainer)->Step().ok());
  ASSERT_EQ(probe->seen_condition.sizes(), (std::vector<int64_t>{64, 4, 2}));
  for (int64_t b = 0; b < 64; ++b) {
    const torch::Tensor c = probe->seen_condition[b];
    const float i = c[0][1].item<float>();
    for (int j = 0; j < 3; ++j) {
      EXPECT_FLOAT_EQ(c[j][0].item<float>(), 0.0f) << b << " history state " << j;
      EXPECT_FLOAT_EQ(c[j][1].item<float>(), i) << b;
    }
    EXPECT_FLOAT_EQ(c[3][0].item<float>(), 19.0f + 5 * i) << b;  // the goal
    // The plan begins one skip (2 states) after the present, the history's last state.
    EXPECT_FLOAT_EQ(probe->seen_x[b][0][0].item<float>(), 2.0f) << b;
  }
}

TEST_F(TrainTest, TrainerValidatesOptions) {
  TrainOptions options = SmallOptions(10);
  options.batch_size = 0;
  absl::StatusOr<std::unique_ptr<Trainer>> trainer =
      Trainer::Create(std::make_shared<TinyMlp>(), "tiny", Walks(4), {}, options);
  ASSERT_EQ(trainer.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(trainer.status().message(), HasSubstr("train.batch_size"));
  options = SmallOptions(10);
  options.fixed_first_states = kHorizon;
  EXPECT_FALSE(Trainer::Create(std::make_shared<TinyMlp>(), "tiny", Walks(4), {}, options).ok());
}

TEST_F(TrainTest, SeededRunsAreIdenticalAndLearn) {
  const std::vector<torch::Tensor> data = Walks(12);
  const auto losses = [&](uint64_t seed) {
    torch::manual_seed(3);  // same initial weights
    TrainOptions options = SmallOptions(300);
    options.seed = seed;
    auto trainer = *Trainer::Create(std::make_shared<TinyMlp>(), "tiny", data, {}, options);
    std::vector<double> result;
    EXPECT_TRUE(trainer
                    ->Train([&](const TrainProgress& progress) {
                      EXPECT_EQ(progress.step, static_cast<int64_t>(result.size()) + 1);
                      EXPECT_EQ(progress.total_steps, 300);
                      EXPECT_GT(progress.steps_per_second, 0);
                      result.push_back(progress.loss);
                      return absl::OkStatus();
                    })
                    .ok());
    return result;
  };
  const std::vector<double> a = losses(42), b = losses(42), c = losses(43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double first = 0, last = 0;
  for (int i = 0; i < 30; ++i) {
    first += a[i];
    last += a[a.size() - 1 - i];
  }
  EXPECT_LT(last, 0.8 * first) << "the loss should fall";
}

TEST_F(TrainTest, CheckpointRoundTripAndExactResume) {
  const std::vector<torch::Tensor> data = Walks(10);
  torch::manual_seed(5);
  auto straight = *Trainer::Create(std::make_shared<TinyMlp>(), "tiny", data, {}, SmallOptions(40));
  const std::vector<double> expected = RunSteps(*straight);

  torch::manual_seed(5);
  auto first = *Trainer::Create(std::make_shared<TinyMlp>(), "tiny", data, {}, SmallOptions(40));
  std::vector<double> losses = RunSteps(*first, 20);
  const std::string bytes = *first->SaveCheckpoint();

  // Decoded fields equal the trainer's state.
  Checkpoint decoded = *DecodeCheckpoint(bytes);
  EXPECT_EQ(decoded.model_config, "tiny");
  EXPECT_EQ(decoded.step, 20);
  EXPECT_EQ(decoded.train.batch_size, 16);
  EXPECT_EQ(decoded.train.seed, 42u);
  EXPECT_TRUE(decoded.train.shift_augmentation);
  EXPECT_EQ(decoded.diffusion.schedule, Schedule::kCosine);
  EXPECT_TRUE(torch::equal(decoded.normalizer.min(), first->normalizer().min()));
  EXPECT_TRUE(torch::equal(decoded.normalizer.max(), first->normalizer().max()));
  EXPECT_TRUE(SameTensors(decoded.weights, ModuleState(*first->model())));
  ASSERT_EQ(decoded.ema.size(), 5u);  // 4 parameters + 1 buffer
  for (size_t i = 0; i < first->ema().size(); ++i) {
    EXPECT_TRUE(torch::equal(decoded.ema[i].second, first->ema()[i]));
    EXPECT_FALSE(torch::equal(decoded.ema[i].second, decoded.weights[i].second));
  }

  torch::manual_seed(99);  // the resumed network must take the stored weights, not fresh ones
  auto resumed = *Trainer::Resume(bytes, TinyFactory(), data);
  EXPECT_EQ(resumed->step(), 20);
  EXPECT_TRUE(SameTensors(ModuleState(*resumed->model()), ModuleState(*first->model())));
  // AdamW state per parameter.
  const auto& original_state = first->optimizer().state();
  const auto& restored_state = resumed->optimizer().state();
  ASSERT_EQ(original_state.size(), restored_state.size());
  const std::vector<torch::Tensor> a = first->model()->parameters();
  const std::vector<torch::Tensor> b = resumed->model()->parameters();
  for (size_t i = 0; i < a.size(); ++i) {
    const auto& sa = static_cast<const torch::optim::AdamWParamState&>(
        *original_state.at(c10::guts::to_string(a[i].unsafeGetTensorImpl())));
    const auto& sb = static_cast<const torch::optim::AdamWParamState&>(
        *restored_state.at(c10::guts::to_string(b[i].unsafeGetTensorImpl())));
    EXPECT_EQ(sa.step(), sb.step());
    EXPECT_TRUE(torch::equal(sa.exp_avg(), sb.exp_avg()));
    EXPECT_TRUE(torch::equal(sa.exp_avg_sq(), sb.exp_avg_sq()));
  }

  const std::vector<double> rest = RunSteps(*resumed);
  losses.insert(losses.end(), rest.begin(), rest.end());
  EXPECT_EQ(losses, expected);  // bit-identical
  EXPECT_TRUE(SameTensors(ModuleState(*resumed->model()), ModuleState(*straight->model())));
  for (size_t i = 0; i < straight->ema().size(); ++i) {
    EXPECT_TRUE(torch::equal(resumed->ema()[i], straight->ema()[i]));
  }
  // EMA weights load into a fresh network for sampling.
  TinyMlp sampler_model;
  ASSERT_TRUE(resumed->CopyEmaTo(sampler_model).ok());
  EXPECT_TRUE(torch::equal(sampler_model.parameters()[0], resumed->ema()[0]));
}

TEST_F(TrainTest, WarmUpRisesLinearlyThenTheCosineSpansTheRemainingSteps) {
  TrainOptions options = SmallOptions(20);
  options.warmup_steps = 5;
  auto trainer = *Trainer::Create(std::make_shared<TinyMlp>(), "tiny", Walks(4), {}, options);
  constexpr double kPi = 3.14159265358979323846;
  EXPECT_DOUBLE_EQ(trainer->LearningRate(0), 1e-3 * 1 / 5);
  EXPECT_DOUBLE_EQ(trainer->LearningRate(3), 1e-3 * 4 / 5);
  EXPECT_DOUBLE_EQ(trainer->LearningRate(4), 1e-3);
  EXPECT_DOUBLE_EQ(trainer->LearningRate(5), 1e-3);  // the cosine's start
  EXPECT_DOUBLE_EQ(trainer->LearningRate(15), 1e-3 * 0.5 * (1 + std::cos(kPi * 10 / 15)));
  // The optimiser steps at the rates reported.
  std::vector<double> rates;
  ASSERT_TRUE(trainer
                  ->Train([&](const TrainProgress& p) {
                    rates.push_back(p.learning_rate);
                    const auto& group = trainer->optimizer().param_groups().front();
                    EXPECT_DOUBLE_EQ(
                        static_cast<const torch::optim::AdamWOptions&>(group.options()).lr(),
                        p.learning_rate);
                    return absl::OkStatus();
                  })
                  .ok());
  ASSERT_EQ(rates.size(), 20u);
  EXPECT_DOUBLE_EQ(rates[0], 2e-4);
  EXPECT_LT(rates[19], 1e-4);
  // Stored in the checkpoint.
  EXPECT_EQ(DecodeCheckpoint(*trainer->SaveCheckpoint())->train.warmup_steps, 5);

  options.warmup_steps = 20;
  absl::StatusOr<std::unique_ptr<Trainer>> refused =
      Trainer::Create(std::make_shared<TinyMlp>(), "tiny", Walks(4), {}, options);
  ASSERT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(refused.status().message(), HasSubstr("train.warmup_steps"));
}

TEST_F(TrainTest, WindowAndEndpointOptionsAreStoredInCheckpointsAndRangeChecked) {
  TrainOptions options = SmallOptions(2);
  options.endpoint_conditions = 0.25;
  options.inpaint_endpoint_conditions = true;
  options.start_windows = 0.5;
  auto trainer = *Trainer::Create(std::make_shared<TinyMlp>(), "tiny", Walks(4), {}, options);
  RunSteps(*trainer);
  const Checkpoint stored = *DecodeCheckpoint(*trainer->SaveCheckpoint());
  EXPECT_EQ(stored.train.endpoint_conditions, 0.25);
  EXPECT_TRUE(stored.train.inpaint_endpoint_conditions);
  EXPECT_EQ(stored.train.start_windows, 0.5);
  options.endpoint_conditions = 1.5;
  absl::StatusOr<std::unique_ptr<Trainer>> refused =
      Trainer::Create(std::make_shared<TinyMlp>(), "tiny", Walks(4), {}, options);
  EXPECT_THAT(refused.status().message(), HasSubstr("train.endpoint_conditions"));
  options.endpoint_conditions = 0.25;
  options.start_windows = -0.1;
  refused = Trainer::Create(std::make_shared<TinyMlp>(), "tiny", Walks(4), {}, options);
  EXPECT_THAT(refused.status().message(), HasSubstr("train.start_windows"));
}

TEST_F(TrainTest, EncodeDecodeKeepsBinaryConfig) {
  Checkpoint checkpoint;
  checkpoint.model_config = std::string("a\0b\xff", 4);
  checkpoint.diffusion = {Schedule::kLinear, TimeForm::kDiscrete, 50, Prediction::kClean, 250.0};
  checkpoint.train = SmallOptions(7);
  checkpoint.train.seed = ~0ull;
  checkpoint.step = 3;
  checkpoint.normalizer = Normalizer::Identity(2);
  checkpoint.weights = {{"w", torch::randn({2, 3})}};
  checkpoint.ema = {{"w", torch::randn({2, 3})}};
  checkpoint.optimizer_state = "opt";
  checkpoint.rng_state = MakeGenerator(1).get_state();
  const Checkpoint back = *DecodeCheckpoint(*EncodeCheckpoint(checkpoint));
  EXPECT_EQ(back.model_config, checkpoint.model_config);
  EXPECT_EQ(back.diffusion.form, TimeForm::kDiscrete);
  EXPECT_EQ(back.diffusion.train_steps, 50);
  EXPECT_EQ(back.diffusion.prediction, Prediction::kClean);
  EXPECT_EQ(back.diffusion.time_scale, 250.0);
  EXPECT_EQ(back.train.seed, ~0ull);
  EXPECT_EQ(back.train.fixed_first_states, 1);
  EXPECT_DOUBLE_EQ(back.train.ema_rate, 0.9);
  EXPECT_TRUE(SameTensors(back.weights, checkpoint.weights));
  EXPECT_TRUE(SameTensors(back.ema, checkpoint.ema));
  EXPECT_EQ(back.optimizer_state, "opt");
  EXPECT_TRUE(torch::equal(back.rng_state, checkpoint.rng_state));
}

TEST_F(TrainTest, CorruptCheckpointsAreDataLoss) {
  auto trainer =
      *Trainer::Create(std::make_shared<TinyMlp>(), "tiny", Walks(4), {}, SmallOptions(2));
  const std::string bytes = *trainer->SaveCheckpoint();
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x5a;
  std::string wrong_magic = bytes;
  wrong_magic[0] = 'X';
  // A well-framed payload that is not an archive reaches the LibTorch reader.
  std::string garbage = "not a zip archive at all, just bytes";
  std::string framed = bytes.substr(0, 24) + garbage;
  for (int i = 0; i < 8; ++i) {
    framed[8 + i] = static_cast<char>((garbage.size() >> (8 * i)) & 0xff);
    framed[16 + i] = static_cast<char>((Fnv1a64(garbage) >> (8 * i)) & 0xff);
  }
  for (const std::string& bad :
       {flipped, wrong_magic, framed, bytes.substr(0, bytes.size() - 10), std::string()}) {
    EXPECT_EQ(DecodeCheckpoint(bad).status().code(), absl::StatusCode::kDataLoss);
    EXPECT_EQ(Trainer::Resume(bad, TinyFactory(), Walks(4)).status().code(),
              absl::StatusCode::kDataLoss);
  }
  EXPECT_THAT(DecodeCheckpoint(framed).status().message(), HasSubstr("unreadable archive"));
  EXPECT_TRUE(Trainer::Resume(bytes, TinyFactory(), Walks(4)).ok()) << "step-0 checkpoints resume";
  // A rebuilt network that does not fit the stored weights is refused, not half-loaded.
  struct Other : DenoiserImpl {
    Other() { register_module("first", torch::nn::Linear(3, 3)); }
    torch::Tensor forward(const torch::Tensor& x, const torch::Tensor&) override { return x; }
  };
  const ModelFactory other =
      [](const Checkpoint&) -> absl::StatusOr<std::shared_ptr<DenoiserImpl>> {
    return std::make_shared<Other>();
  };
  EXPECT_EQ(Trainer::Resume(bytes, other, Walks(4)).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace stitchlab::planner
