#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "worker/planner/diffusion/diffusion.h"
#include "worker/planner/models/denoiser.h"
#include "worker/planner/torch.h"
#include "worker/planner/train/checkpoint.h"
#include "worker/planner/train/normalizer.h"
#include "worker/planner/train/thread_team.h"
#include "worker/planner/train/train_options.h"
#include "worker/planner/train/windows.h"

namespace stitchlab::planner {

struct TrainProgress {
  int64_t step = 0;  // optimiser steps taken, this one included.
  int64_t total_steps = 0;
  double loss = 0;              // this step's training loss.
  double learning_rate = 0;     // the rate this step used.
  double steps_per_second = 0;  // over the current Train() call.
};

// Called after every step; may save a checkpoint. A non-OK status stops Train() and is returned.
using ProgressCallback = std::function<absl::Status(const TrainProgress&)>;

// Builds a fresh network for a checkpoint: from its model_config, with state dimension
// checkpoint.normalizer.dim() and horizon checkpoint.train.horizon.
using ModelFactory =
    std::function<absl::StatusOr<std::shared_ptr<DenoiserImpl>>(const Checkpoint& checkpoint)>;

// Trains a denoiser on the windows of a dataset (docs/spec.md §4): AdamW with an optional linear
// warm-up and cosine learning-rate decay over TrainOptions::steps, optional gradient-norm clipping,
// an EMA of the parameters for sampling. Owns its generator, seeded from TrainOptions::seed, for
// windows, shifts, times and noise; the global generator is never touched (seed it before building
// the model if the initial weights must repeat). Runs are bit-identical for a given seed and
// torch::get_num_threads(), and a run resumed from a checkpoint continues exactly as if
// uninterrupted. Shares the model with the caller; one thread at a time.
class Trainer {
 public:
  // `trajectories` [L_i, D] in raw units; they are normalised (a normaliser is fitted unless
  // options.normalize is false) and windowed at options.horizon / options.skip.
  // InvalidArgumentError naming the field for bad options or data.
  static absl::StatusOr<std::unique_ptr<Trainer>> Create(
      std::shared_ptr<DenoiserImpl> model, std::string model_config,
      const std::vector<torch::Tensor>& trajectories, const DiffusionOptions& diffusion,
      const TrainOptions& options);

  // Continues the run saved in `checkpoint` (EncodeCheckpoint bytes) on the same trajectories;
  // `factory` rebuilds the network from the decoded checkpoint. DataLossError for corrupt
  // bytes; InvalidArgumentError when the rebuilt network does not fit the stored weights.
  static absl::StatusOr<std::unique_ptr<Trainer>> Resume(
      std::string_view checkpoint, const ModelFactory& factory,
      const std::vector<torch::Tensor>& trajectories);
  // The same from a decoded checkpoint and a freshly built `model`.
  static absl::StatusOr<std::unique_ptr<Trainer>> Resume(
      const Checkpoint& checkpoint, std::shared_ptr<DenoiserImpl> model,
      const std::vector<torch::Tensor>& trajectories);

  // One optimiser step; returns its loss. InternalError on a non-finite loss (the weights are
  // left as they were) or a LibTorch failure.
  absl::StatusOr<double> Step();
  // Steps until step() == options().steps, reporting each step to `progress` (may be null).
  absl::Status Train(const ProgressCallback& progress = nullptr);

  // The compute choices of the job at hand (TrainOptions::bf16, data_parallel, fused_update),
  // which a checkpoint does not carry: a resumed run takes them from the job that resumes it.
  void SetCompute(bool bf16, bool data_parallel, bool fused_update) {
    options_.bf16 = bf16;
    options_.data_parallel = data_parallel;
    options_.fused_update = fused_update;
  }

  int64_t step() const { return step_; }
  const TrainOptions& options() const { return options_; }
  const Diffusion& diffusion() const { return diffusion_; }
  const Normalizer& normalizer() const { return normalizer_; }
  const WindowDataset& windows() const { return windows_; }
  const std::shared_ptr<DenoiserImpl>& model() const { return model_; }
  const torch::optim::AdamW& optimizer() const { return *optimizer_; }
  // EMA parameters, in the order of model()->parameters().
  const std::vector<torch::Tensor>& ema() const { return ema_; }
  // The training mask [1, H, D] (bool; true = given clean), undefined when none.
  const torch::Tensor& mask() const { return mask_; }
  // lr · (step + 1) / W during a warm-up of W steps, then lr · (1 + cos(π (step − W) / (steps −
  // W))) / 2.
  double LearningRate(int64_t step) const;

  // Copies the EMA weights (and the model's buffers) into `target`, a network of the same
  // architecture, e.g. for sampling.
  absl::Status CopyEmaTo(torch::nn::Module& target) const;
  // The complete state; EncodeCheckpoint(Snapshot()) is what SaveCheckpoint returns.
  absl::StatusOr<Checkpoint> Snapshot() const;
  absl::StatusOr<std::string> SaveCheckpoint() const;

 private:
  Trainer(std::shared_ptr<DenoiserImpl> model, std::string model_config, Diffusion diffusion,
          const TrainOptions& options, Normalizer normalizer, WindowDataset windows);

  NamedTensors EmaState() const;
  // The loss of `terms` and its gradient in the parameters' .grad: in one pass, or in `shares`
  // side by side on team_ (TrainOptions::data_parallel). InternalError for a non-finite loss.
  absl::StatusOr<double> LossAndGradients(const LossTerms& terms, int shares);
  double ShareLossesAndGradients(const LossTerms& terms, int shares);
  // optimizer_->step() and the EMA update, in one pass per parameter (TrainOptions::fused_update);
  // on_team: the parameters split between team_'s threads.
  void FusedUpdate(bool on_team);
  // Runs work(i) for every parameter index, split between team_'s threads by team_ranges_.
  void ForEachParameterOnTeam(const std::function<void(size_t)>& work);

  std::shared_ptr<DenoiserImpl> model_;
  std::string model_config_;
  Diffusion diffusion_;
  TrainOptions options_;
  Normalizer normalizer_;
  WindowDataset windows_;
  torch::Tensor mask_;
  std::vector<torch::Tensor> parameters_;  // model_->parameters(), fixed order.
  std::vector<torch::Tensor> ema_;
  std::unique_ptr<torch::optim::AdamW> optimizer_;
  torch::Generator generator_;
  std::unique_ptr<ThreadTeam> team_;  // data_parallel's threads, made on first use.
  std::vector<size_t> team_ranges_;   // made with team_: parameter i goes to thread t when it
                                      // lies in [team_ranges_[t], team_ranges_[t + 1]).
  int64_t step_ = 0;
};

}  // namespace stitchlab::planner
