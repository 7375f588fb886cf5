#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "worker/planner/diffusion/diffusion.h"
#include "worker/planner/models/denoiser.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {

enum class SamplerKind { kDdpm, kDdim };

struct SamplerOptions {
  SamplerKind kind = SamplerKind::kDdpm;
  int64_t steps = 100;       // denoising steps (network evaluations).
  double temperature = 0.5;  // scales the initial noise only (docs/spec.md §4).
  uint64_t seed = 0;         // for Sample() without a caller's generator.
  // Clip the clean estimate x̂_0 to [-clip, clip] at every step and take ε̂ consistent with it
  // (Diffuser's and CleanDiffuser's clip_denoised; plans live in the normaliser's [-1, 1]).
  // 0: no clipping. Without it, ε̂-prediction at the top levels divides errors by α ≈ 0.008.
  double clip = 1.0;
  // Run the denoiser under BF16 compute (planner/precision.h); the sampler's arithmetic stays
  // float32.
  bool bf16 = false;
};

// What the plans are conditioned on. Known entries (goal conditioning, the fixed first state):
// before sampling and after every step, entries where `mask` is true are overwritten with
// `prior` (bitwise). The observation history of a conditioned network (Diffusion Policy's
// encoder, DenoiserImpl::condition_states). All undefined: unconditional sampling.
struct Inpainting {
  torch::Tensor mask;   // bool, broadcastable to [B, H, D].
  torch::Tensor prior;  // float32, broadcastable to [B, H, D]; only masked entries are read.
  // float32 [B, To (+ 1), D], normalised: the history oldest first, then the goal for networks
  // that read one (DenoiserImpl::reads_goal).
  torch::Tensor observations;
};

// What the per-step callback sees: the step x_t → x_next between two levels of the schedule.
struct SamplerStep {
  int64_t step = 0;   // steps taken before this one: 0 … steps − 1.
  int64_t level = 0;  // schedule index of x_t: steps … 1 (x_next is at level − 1; 0 is clean).
  NoiseLevel from, to;
  const torch::Tensor& x_t;     // [B, H, D]; a leaf that requires grad when hooks ask for it.
  const torch::Tensor& x_next;  // [B, H, D]; carries this one step's graph in that case.
  // The network's condition at this step (history or neighbours; undefined when none). A
  // condition made from x_t by SampleHooks::condition_of carries x_t's graph.
  const torch::Tensor& condition;
};

struct SampleHooks {
  // Called after every step; a non-OK status stops sampling and is returned.
  std::function<absl::Status(const SamplerStep&)> on_step;
  // Called before every step with x_t and its level: the network's condition for that step,
  // replacing inpainting.observations (CompDiffuser's neighbours, which move as x does).
  std::function<torch::Tensor(const torch::Tensor& x_t, int64_t level)> condition_of;
  // Run each step with autograd on, so that on_step can take ∂x_next/∂x_t (e.g.
  // torch::autograd::grad({x_next[:, centre].sum()}, {x_t})). Off: the whole loop runs under
  // torch::NoGradGuard. The random draws are the same either way.
  bool gradients = false;
};

// DDPM and DDIM samplers of a VP diffusion process (CleanDiffuser's "ddpm"/"ddim" updates in
// the α/σ form). The schedule has steps + 1 levels: level 0 is clean (α = 1, σ = 0) and levels
// 1 … steps spread evenly over the trained range, the top one at the largest trained time
// (continuous: t from kMinTime to MaxTime; discrete: grid indices rounded from 0 to T − 1, each
// visited at most once). Immutable after Create; one Sampler may serve several threads if each
// passes its own model and generator.
class Sampler {
 public:
  // InvalidArgumentError naming the field for steps < 1, a negative or non-finite temperature,
  // or a discrete-form process asked for more steps than diffusion.train_steps.
  static absl::StatusOr<Sampler> Create(const Diffusion& diffusion, const SamplerOptions& options);

  const SamplerOptions& options() const { return options_; }
  const Diffusion& diffusion() const { return diffusion_; }
  int64_t steps() const { return options_.steps; }
  // levels()[0] is the clean level, levels()[steps()] the level of the initial noise.
  const std::vector<NoiseLevel>& levels() const { return levels_; }

  // temperature · ε of shape [batch, horizon, state_dim], with the inpainted entries set.
  torch::Tensor InitialNoise(int64_t batch, int64_t horizon, int64_t state_dim,
                             const Inpainting& inpainting, torch::Generator& generator) const;

  // One reverse step of x (at `level`, 1 ≤ level ≤ steps) to level − 1, inpainted entries
  // reset. Differentiable in x when grad mode is on. Throws c10::Error on shape errors.
  torch::Tensor Step(DenoiserImpl& model, const torch::Tensor& x, int64_t level,
                     const Inpainting& inpainting, torch::Generator& generator) const;

  // Draws [batch, horizon, state_dim] plans (float32, in the model's normalised space) with a
  // generator seeded from options().seed. The model is put in eval mode for the call and its
  // mode restored.
  absl::StatusOr<torch::Tensor> Sample(DenoiserImpl& model, int64_t batch, int64_t horizon,
                                       int64_t state_dim, const Inpainting& inpainting = {},
                                       const SampleHooks& hooks = {}) const;
  // The same, continuing the caller's generator (successive batches differ).
  absl::StatusOr<torch::Tensor> Sample(DenoiserImpl& model, int64_t batch, int64_t horizon,
                                       int64_t state_dim, const Inpainting& inpainting,
                                       const SampleHooks& hooks, torch::Generator& generator) const;

 private:
  Sampler(const Diffusion& diffusion, const SamplerOptions& options, std::vector<NoiseLevel> levels)
      : diffusion_(diffusion), options_(options), levels_(std::move(levels)) {}

  Diffusion diffusion_;
  SamplerOptions options_;
  std::vector<NoiseLevel> levels_;
};

}  // namespace stitchlab::planner
