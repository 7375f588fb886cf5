// The trainer's fast-path step choices. Data-parallel steps (TrainOptions::data_parallel): the
// batch split into shares that run side by side on a ThreadTeam must compute the loss and
// gradients of one pass over the whole batch, to float summation order, for every kind of
// network (fast and reference paths, positional encodings, observation and neighbour
// conditions), and repeat bit for bit. The fused update (TrainOptions::fused_update) must be
// AdamW's and the EMA's to float rounding, in AdamW's own state.
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "gtest/gtest.h"
#include "worker/planner/models/model_factory.h"
#include "worker/planner/torch.h"
#include "worker/planner/train/thread_team.h"
#include "worker/planner/train/trainer.h"

namespace stitchlab::planner {
namespace {

constexpr int64_t kStateDim = 2, kHorizon = 16;

struct NamedCase {
  std::string name;
  ModelOptions model;
};

std::vector<NamedCase> Cases() {
  std::vector<NamedCase> cases;
  ModelOptions eqnet;
  eqnet.eqnet.channels = 16;
  eqnet.eqnet.depth = 2;
  eqnet.eqnet.fourier_features = 2;
  eqnet.time_embedding_dim = 8;
  cases.push_back({"fast eqnet", eqnet});
  ModelOptions encoded = eqnet;
  encoded.eqnet.positional_encoding = PositionalEncoding::kStandard;
  cases.push_back({"fast eqnet + posenc", encoded});
  ModelOptions reference = eqnet;
  reference.kernels = Kernels::kReference;
  cases.push_back({"reference eqnet", reference});
  ModelOptions unet;
  unet.architecture = Architecture::kUNet;
  unet.unet.model_dim = 8;
  unet.unet.dim_mults = {1, 2};
  unet.time_embedding_dim = 8;
  cases.push_back({"fast unet", unet});
  ModelOptions chunk = unet;
  chunk.neighbour_overlap = 4;  // backbone on 16 + 8 states
  chunk.unet.dim_mults = {1, 2, 2};
  cases.push_back({"compdiffuser chunk unet", chunk});
  ModelOptions dit;
  dit.architecture = Architecture::kDiT;
  dit.dit.d_model = 32;
  dit.dit.depth = 2;
  dit.dit.heads = 2;
  dit.time_embedding_dim = 16;
  cases.push_back({"dit", dit});
  ModelOptions chi;
  chi.architecture = Architecture::kChiUNet;
  chi.chi_unet.model_dim = 8;
  chi.chi_unet.dim_mults = {1, 2};
  chi.chi_unet.time_embedding_dim = 16;
  chi.chi_unet.observation_states = 2;
  cases.push_back({"chi unet + encoder", chi});
  return cases;
}

std::vector<torch::Tensor> Walks() {
  torch::manual_seed(3);
  std::vector<torch::Tensor> out;
  for (int i = 0; i < 6; ++i) out.push_back(torch::randn({60, kStateDim}).cumsum(0));
  return out;
}

TrainOptions Options(int64_t batch, bool data_parallel) {
  TrainOptions options;
  options.steps = 10;
  options.batch_size = batch;
  options.horizon = kHorizon;
  options.skip = 1;
  options.learning_rate = 1e-4;
  options.data_parallel = data_parallel;
  return options;
}

struct After {
  std::vector<double> losses;
  std::vector<torch::Tensor> weights, grads;
};

// `steps` steps from the weights of seed 5 on `threads` threads.
After Train(const ModelOptions& model, const TrainOptions& options, int threads, int steps) {
  torch::set_num_threads(threads);
  std::shared_ptr<DenoiserImpl> network = *MakeSeededDenoiser(model, kStateDim, kHorizon, 5);
  auto trainer = Trainer::Create(network, "config", Walks(), {}, options);
  EXPECT_TRUE(trainer.ok()) << trainer.status();
  After after;
  for (int i = 0; i < steps; ++i) {
    absl::StatusOr<double> loss = (*trainer)->Step();
    EXPECT_TRUE(loss.ok()) << loss.status();
    after.losses.push_back(loss.ok() ? *loss : NAN);
  }
  for (const torch::Tensor& p : network->parameters()) {
    after.weights.push_back(p.detach().clone());
    after.grads.push_back(p.grad().defined() ? p.grad().clone() : torch::zeros_like(p));
  }
  torch::set_num_threads(1);
  return after;
}

double RelativeError(const torch::Tensor& a, const torch::Tensor& b) {
  return (a - b).abs().max().item<double>() / std::max(b.abs().max().item<double>(), 1e-6);
}

// Batches of 8 and 7 (shares 3 and 4) on 2 threads, and 3 threads: the step's loss and
// gradients are the one-pass step's, and the weights after it differ by summation order only.
TEST(DataParallelTest, SharesComputeTheOnePassStep) {
  for (const NamedCase& c : Cases()) {
    for (const auto& [batch, threads] : {std::pair{8, 2}, std::pair{7, 2}, std::pair{8, 3}}) {
      SCOPED_TRACE(c.name + ", batch " + std::to_string(batch) + ", " + std::to_string(threads) +
                   " threads");
      const After one = Train(c.model, Options(batch, false), 1, 1);
      const After shared = Train(c.model, Options(batch, true), threads, 1);
      ASSERT_EQ(one.grads.size(), shared.grads.size());
      EXPECT_NEAR(shared.losses[0], one.losses[0], 1e-5 * std::abs(one.losses[0]));
      for (size_t i = 0; i < one.grads.size(); ++i) {
        EXPECT_LT(RelativeError(shared.grads[i], one.grads[i]), 1e-4) << "parameter " << i;
        // Adam's first step is ≈ lr·sign(grad): compared where the gradient is clearly signed.
        const torch::Tensor signed_grad =
            one.grads[i].abs() > 1e-3 * one.grads[i].abs().max().item<double>();
        EXPECT_LT(((shared.weights[i] - one.weights[i]).abs() * signed_grad).max().item<double>(),
                  1e-6)
            << "parameter " << i;
      }
    }
  }
}

// Bit-identical for a given seed and thread count, as one-pass runs are.
TEST(DataParallelTest, RunsRepeatBitForBit) {
  const ModelOptions model = Cases()[0].model;
  const After a = Train(model, Options(8, true), 2, 4), b = Train(model, Options(8, true), 2, 4);
  EXPECT_EQ(a.losses, b.losses);
  for (size_t i = 0; i < a.weights.size(); ++i) {
    EXPECT_TRUE(torch::equal(a.weights[i], b.weights[i])) << "parameter " << i;
  }
}

// Three steps with the fused update and three with AdamW and the EMA as LibTorch ops: the same
// weights, EMA and optimiser moments to float rounding; and the state is AdamW's own, so that
// AdamW continues a fused run (as after a checkpoint written by one and resumed by the other).
TEST(FusedUpdateTest, IsAdamWAndTheEmaInAdamWsState) {
  torch::set_num_threads(1);
  const auto trainer_for = [](bool fused) {
    TrainOptions options = Options(8, false);
    options.learning_rate = 1e-3;
    options.weight_decay = 1e-2;
    options.ema_rate = 0.9;
    options.fused_update = fused;
    auto network = *MakeSeededDenoiser(Cases()[0].model, kStateDim, kHorizon, 5);
    return *Trainer::Create(network, "config", Walks(), {}, options);
  };
  std::unique_ptr<Trainer> fused = trainer_for(true), ops = trainer_for(false);
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(fused->Step().ok());
    ASSERT_TRUE(ops->Step().ok());
  }
  const std::vector<torch::Tensor> a = fused->model()->parameters(), b = ops->model()->parameters();
  const auto& fused_states = fused->optimizer().state();
  const auto& op_states = ops->optimizer().state();
  ASSERT_EQ(fused_states.size(), a.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_LT(RelativeError(a[i], b[i]), 1e-5) << "parameter " << i;
    EXPECT_LT(RelativeError(fused->ema()[i], ops->ema()[i]), 1e-5) << "EMA " << i;
    const auto& f = static_cast<const torch::optim::AdamWParamState&>(
        *fused_states.at(c10::guts::to_string(a[i].unsafeGetTensorImpl())));
    const auto& o = static_cast<const torch::optim::AdamWParamState&>(
        *op_states.at(c10::guts::to_string(b[i].unsafeGetTensorImpl())));
    EXPECT_EQ(f.step(), 3);
    EXPECT_LT(RelativeError(f.exp_avg(), o.exp_avg()), 1e-5) << "m " << i;
    EXPECT_LT(RelativeError(f.exp_avg_sq(), o.exp_avg_sq()), 1e-5) << "v " << i;
  }
  // AdamW continues from the fused state: no fresh state is made, and the step counts on.
  fused->SetCompute(false, false, false);
  ASSERT_TRUE(fused->Step().ok());
  ASSERT_TRUE(ops->Step().ok());
  EXPECT_EQ(fused->optimizer().state().size(), a.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_LT(RelativeError(a[i], b[i]), 1e-5) << "parameter " << i;
  }
}

// With data-parallel steps the trainer sums the shares' gradients and runs the fused update on
// its team, each parameter on one thread, while its caller runs on one thread for the step: the
// weights and EMA are those of the op-by-op update of the same steps, and the caller's thread
// count is as it was after every step.
TEST(DataParallelTest, TheFusedUpdateOnTheTeamIsAdamWAndTheEma) {
  for (const NamedCase& c : Cases()) {
    for (int threads : {2, 3}) {
      SCOPED_TRACE(c.name + ", " + std::to_string(threads) + " threads");
      torch::set_num_threads(threads);
      const auto trainer_for = [&](bool fused) {
        TrainOptions options = Options(8, true);
        options.learning_rate = 1e-3;
        options.ema_rate = 0.9;
        options.fused_update = fused;
        auto network = *MakeSeededDenoiser(c.model, kStateDim, kHorizon, 5);
        return *Trainer::Create(network, "config", Walks(), {}, options);
      };
      std::unique_ptr<Trainer> fused = trainer_for(true), ops = trainer_for(false);
      for (int i = 0; i < 3; ++i) {
        ASSERT_TRUE(fused->Step().ok());
        EXPECT_EQ(at::get_num_threads(), threads);
        ASSERT_TRUE(ops->Step().ok());
      }
      const std::vector<torch::Tensor> a = fused->model()->parameters(),
                                       b = ops->model()->parameters();
      for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_LT(RelativeError(a[i], b[i]), 1e-5) << "parameter " << i;
        EXPECT_LT(RelativeError(fused->ema()[i], ops->ema()[i]), 1e-5) << "EMA " << i;
      }
      torch::set_num_threads(1);
    }
  }
}

TEST(ThreadTeamTest, RunsEveryShareOnItsOwnThreadOfOneAndRethrows) {
  torch::set_num_threads(2);
  ThreadTeam team(3);
  EXPECT_EQ(at::get_num_threads(), 2);  // the caller's setting is left as it was
  std::vector<int> threads(3, 0);
  std::vector<std::thread::id> ids(3);
  team.Run([&](int share) {
    threads[share] = at::get_num_threads();
    ids[share] = std::this_thread::get_id();
  });
  EXPECT_EQ(threads, (std::vector<int>{1, 1, 1}));
  EXPECT_NE(ids[0], ids[1]);
  EXPECT_NE(ids[1], ids[2]);
  EXPECT_NE(ids[0], std::this_thread::get_id());
  EXPECT_THROW(team.Run([](int share) {
    if (share == 1) throw std::runtime_error("share 1");
  }),
               std::runtime_error);
  int ran = 0;
  team.Run([&](int) { __atomic_add_fetch(&ran, 1, __ATOMIC_RELAXED); });
  EXPECT_EQ(ran, 3);  // a throw leaves the team usable
  torch::set_num_threads(1);
}

}  // namespace
}  // namespace stitchlab::planner
