#pragma once

#include <cstdint>

#include "absl/status/statusor.h"
#include "worker/planner/diffusion/sampler.h"
#include "worker/planner/models/denoiser.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {

// CompDiffuser's parallel inference (Luo et al. 2025; the paper's appendix "baseline"): a plan
// of K chunks of `horizon` states, each overlapping its neighbours by N = model.
// neighbour_overlap() states, all denoised in one batch. Before every step each chunk is given
// its neighbours' current noisy overlaps; the first chunk's missing previous neighbour is the
// start repeated N times and the last chunk's missing next one the goal repeated (each noised
// to the step's level with noise of its own), or the chunk's own last N states when there is no
// goal. With inpaint_endpoints the start is also inpainted as the first chunk's first state, and
// the goal, when given, as the last chunk's last state; without, every state is denoised.
// Returns the chunks [batch, K, horizon, D], normalised.
// kParallel: every chunk of every plan in one batch per step, each given its neighbours'
// overlaps at the step's level. `hooks` may add on_step and gradients (the chunks are the
// batch: row b·K + c is chunk c of plan b); the neighbours are SampleChunks' own condition_of.
// kInterleaved: per step the chunks go first to last, one network call of the batch each;
// chunk c reads chunk c − 1's overlap already taken to the next level and chunk c + 1's not yet
// (CompDiffuser's released 'interleave' sampler). No hooks.
enum class ChunkSchedule { kParallel, kInterleaved };
struct ChunkedPlan {
  int64_t chunks = 5;
  torch::Tensor start;  // [batch, D], normalised.
  torch::Tensor goal;   // [batch, D], normalised; undefined: none.
  bool inpaint_endpoints = true;
  ChunkSchedule schedule = ChunkSchedule::kParallel;
};
absl::StatusOr<torch::Tensor> SampleChunks(const Sampler& sampler, DenoiserImpl& model,
                                           int64_t batch, int64_t horizon, int64_t state_dim,
                                           const ChunkedPlan& plan, torch::Generator& generator,
                                           const SampleHooks& hooks = {});

// The chunks [batch, K, H, D] stitched into [batch, K·H − (K − 1)·N, D]: outside the overlaps
// each chunk's own states; in an overlap, chunk k's last N states a and chunk k+1's first N
// states b blended as w_i·a_i + (1 − w_i)·b_i, w_i = (e^(−β i/(N−1)) − e^(−β)) / (1 − e^(−β)),
// i = 0 … N − 1 (CompDiffuser's exponential blending; w_0 = 1, w_(N−1) = 0; N = 1 takes a).
torch::Tensor BlendChunks(const torch::Tensor& chunks, int64_t overlap, double beta = 2.0);

}  // namespace stitchlab::planner
