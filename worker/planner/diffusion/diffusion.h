#pragma once

#include <cstdint>
#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "worker/planner/diffusion/schedule.h"
#include "worker/planner/models/denoiser.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {

inline constexpr double kDefaultTimeScale = 1000;

// What the network predicts (docs/spec.md §4): the noise ε (the paper's maze setting) or the clean
// trajectory x_0 (manipulation; the released maze runs).
enum class Prediction { kNoise, kClean };

// The diffusion process of a model; stored in its checkpoint.
struct DiffusionOptions {
  Schedule schedule = Schedule::kCosine;
  TimeForm form = TimeForm::kContinuous;
  int64_t train_steps = 100;  // T of the discrete grid; ignored by the continuous form.
  Prediction prediction = Prediction::kNoise;
  // Continuous form: the network is given time_scale · t, so that its sinusoidal time embedding
  // (frequencies 1 … 1e-4 rad per unit) resolves the noise levels, as score-based VP models give
  // 999 t. With t itself (scale 1) every feature is a near-linear function of t and the
  // network learns the noise level slowly. Checkpoints from before this option read as 1.
  double time_scale = kDefaultTimeScale;
};

// A noise level of the process: the time value the network is given (t, or k as a float) and
// the matching α and σ.
struct NoiseLevel {
  double network_time = 0;
  double alpha = 1;
  double sigma = 0;
};

// One training example set drawn by Diffusion::AddNoise. Shapes [B, H, D] except
// network_time [B] (float32).
struct NoisedBatch {
  torch::Tensor x_t;           // α x_0 + σ ε, with masked entries equal to x_0.
  torch::Tensor network_time;  // what the denoiser is given.
  torch::Tensor target;        // ε or x_0, by the prediction target.
  torch::Tensor alpha, sigma;  // [B, 1, 1]: the level each sample was noised to.
};

// How a chunk network's training windows read their outer neighbours (train.endpoint_conditions,
// train.inpaint_endpoint_conditions): with `probability` per window and side, the window's
// endpoint state repeated instead of its own overlap; with `inpaint`, that endpoint is also given
// clean in x_t and left out of the loss, as a plan's start and goal are when sampled with
// inpainting.
struct EndpointConditions {
  double probability = 0;
  bool inpaint = false;
};

// Everything random in one training loss, drawn by Diffusion::DrawLossTerms: the noised batch,
// the network's conditions (history or neighbours' overlaps; undefined when none) and the mask.
// Slice(begin, end) is the same terms for samples [begin, end). With a mask that broadcasts over
// the batch (the trainer's), every sample has as many unmasked entries, so the losses (LossOf)
// of slices, each weighted by its share of the batch, sum to the whole batch's.
struct LossTerms {
  NoisedBatch noised;
  torch::Tensor conditions;
  torch::Tensor mask;
  // The whole batch's mean count of unmasked entries per sample, which LossOf divides by: a
  // per-sample mask (inpainted endpoints) leaves the slices' weighted losses summing to the
  // batch's. Kept by Slice.
  double kept_per_sample = 0;
  int64_t batch() const { return noised.x_t.size(0); }
  LossTerms Slice(int64_t begin, int64_t end) const;
};

// The VP diffusion process: noising for training, the training loss, and the conversions
// between ε- and x_0-prediction. Immutable after Create; thread-safe (random draws use the
// generator passed in, which callers must not share across threads).
//
// Masks: a bool tensor broadcastable to the batch [B, H, D], true where an entry is known
// (inpainted): such entries are given clean to the network and excluded from the loss. An
// undefined tensor means no mask.
class Diffusion {
 public:
  // InvalidArgumentError naming the field when `train_steps` < 1 in the discrete form, or when
  // `time_scale` is not a positive finite number.
  static absl::StatusOr<Diffusion> Create(const DiffusionOptions& options);

  const DiffusionOptions& options() const { return options_; }

  // The level the network sees as `network_time`: time_scale · t (continuous) or grid point k.
  NoiseLevel Level(double network_time) const;
  // The trained range of network times: time_scale · [kMinTime, MaxTime] or [0, T − 1].
  double MinNetworkTime() const;
  double MaxNetworkTime() const;

  // Draws t (continuous: U[kMinTime, MaxTime]; discrete: k ~ U{0 … T−1}) and ε per sample
  // and forms x_t. `x0` is float32 [B, H, D].
  NoisedBatch AddNoise(const torch::Tensor& x0, const torch::Tensor& mask,
                       torch::Generator& generator) const;

  // Mean squared error of model(x_t, t) against the target over the unmasked entries (a 0-dim
  // tensor that carries the graph); `observations`, when defined, is the history a conditioned
  // network reads (DenoiserImpl::ConditionedForward). A network that reads its neighbours'
  // overlaps (neighbour_overlap() = N > 0, CompDiffuser) is given noisy copies of the window's
  // own first and last N states, or as `endpoints` draws per side its endpoint state repeated
  // (NeighbourConditions), that endpoint then inpainted where endpoints.inpaint says: the same
  // level as x_t, noise of their own (the paper's appendix "baseline"). Throws c10::Error on
  // shape errors.
  torch::Tensor Loss(DenoiserImpl& model, const torch::Tensor& x0, const torch::Tensor& mask,
                     torch::Generator& generator, const torch::Tensor& observations = {},
                     const EndpointConditions& endpoints = {}) const;
  // Loss in two halves: the draws (for a network reading `neighbour_overlap` states of each
  // neighbour), then the network's error on them. Loss(...) = LossOf(model, DrawLossTerms(...)).
  LossTerms DrawLossTerms(const torch::Tensor& x0, const torch::Tensor& mask,
                          torch::Generator& generator, const torch::Tensor& observations,
                          const EndpointConditions& endpoints, int64_t neighbour_overlap) const;
  static torch::Tensor LossOf(DenoiserImpl& model, const LossTerms& terms);

  // x_0 = (x_t − σ ε) / α and ε = (x_t − α x_0) / σ. α and σ broadcast against x_t (0-dim
  // tensors, or [B, 1, 1]).
  static torch::Tensor CleanFromNoise(const torch::Tensor& x_t, const torch::Tensor& alpha,
                                      const torch::Tensor& sigma, const torch::Tensor& noise);
  static torch::Tensor NoiseFromClean(const torch::Tensor& x_t, const torch::Tensor& alpha,
                                      const torch::Tensor& sigma, const torch::Tensor& clean);
  // {x_0, ε} from a network output under this process's prediction target.
  std::pair<torch::Tensor, torch::Tensor> CleanAndNoise(const torch::Tensor& x_t,
                                                        const torch::Tensor& alpha,
                                                        const torch::Tensor& sigma,
                                                        const torch::Tensor& prediction) const;

 private:
  explicit Diffusion(const DiffusionOptions& options) : options_(options) {}

  DiffusionOptions options_;
  torch::Tensor grid_alpha_, grid_sigma_;  // discrete form: α, σ at the T grid points (float32).
};

// A CPU generator seeded with `seed`: the planner draws all randomness from generators passed
// in, never from the global one.
torch::Generator MakeGenerator(uint64_t seed);

// Which sides of each training window [B, H, D] read an endpoint state repeated rather than
// their neighbours' overlap: bool [B, 1, 1] each, true with probability p per window and side,
// drawn from `generator` (first side, then last) only when p > 0; undefined when p = 0.
struct EndpointSides {
  torch::Tensor first, last;
};
EndpointSides DrawEndpointSides(int64_t batch, double p, torch::Generator& generator);

// The clean neighbour conditions of training windows x0 [B, H, D] for a chunk network of overlap
// n: [B, 2n, D], the window's first n states then its last n; on the sides `sides` marks, the
// window's first (last) state repeated n times instead, as the start and the goal are for a
// plan's outer chunks.
torch::Tensor NeighbourConditions(const torch::Tensor& x0, int64_t n, const EndpointSides& sides);

// The mask [B, H, D] of windows whose endpoint-conditioned sides also have their endpoint state
// given clean (EndpointConditions::inpaint), or'ed with `mask` (broadcastable, may be
// undefined).
torch::Tensor EndpointMask(const torch::Tensor& mask, const EndpointSides& sides, int64_t horizon,
                           int64_t state_dim);

// Replaces the masked entries of `x` with those of `prior` (bitwise). `mask` undefined: `x`.
torch::Tensor ApplyMask(const torch::Tensor& x, const torch::Tensor& mask,
                        const torch::Tensor& prior);

}  // namespace stitchlab::planner
