#include "worker/planner/diffusion/chunked.h"

#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"

namespace stitchlab::planner {
namespace {

// `state` [batch, D] repeated as [batch, N, D], noised to `level` with noise of its own.
torch::Tensor NoisedRepeat(const torch::Tensor& state, int64_t n, const NoiseLevel& level,
                           torch::Generator& generator) {
  const torch::Tensor repeated = state.unsqueeze(1).expand({state.size(0), n, state.size(1)});
  return level.alpha * repeated +
         level.sigma * torch::randn(repeated.sizes(), generator, torch::kFloat32);
}

// The interleaved schedule (ChunkedPlan::schedule): `inpainting` holds the plan's masks as
// [batch, K, H, D].
absl::StatusOr<torch::Tensor> SampleInterleaved(const Sampler& sampler, DenoiserImpl& model,
                                                int64_t batch, int64_t horizon, int64_t state_dim,
                                                const ChunkedPlan& plan,
                                                const Inpainting& inpainting,
                                                torch::Generator& generator) {
  const int64_t n = model.neighbour_overlap(), k = plan.chunks;
  const std::vector<NoiseLevel>& levels = sampler.levels();
  const bool was_training = model.is_training();
  model.eval();
  torch::NoGradGuard no_grad;
  absl::Status status;
  std::vector<torch::Tensor> chunks;
  try {
    std::vector<Inpainting> own(k);
    if (inpainting.mask.defined()) {
      for (int64_t c = 0; c < k; ++c) {
        own[c].mask = inpainting.mask.select(1, c);
        own[c].prior = inpainting.prior.select(1, c);
      }
    }
    const torch::Tensor initial = sampler.InitialNoise(batch * k, horizon, state_dim, {}, generator)
                                      .view({batch, k, horizon, state_dim});
    for (int64_t c = 0; c < k; ++c) {
      chunks.push_back(ApplyMask(initial.select(1, c), own[c].mask, own[c].prior).contiguous());
    }
    for (int64_t level = sampler.steps(); level >= 1; --level) {
      for (int64_t c = 0; c < k; ++c) {
        const torch::Tensor previous = c > 0
                                           ? chunks[c - 1].slice(1, horizon - n)
                                           : NoisedRepeat(plan.start, n, levels[level], generator);
        const torch::Tensor next = c + 1 < k ? chunks[c + 1].slice(1, 0, n)
                                   : plan.goal.defined()
                                       ? NoisedRepeat(plan.goal, n, levels[level], generator)
                                       : chunks[c].slice(1, horizon - n);
        Inpainting step = own[c];
        step.observations = torch::cat({previous, next}, 1);
        chunks[c] = sampler.Step(model, chunks[c], level, step, generator);
      }
    }
  } catch (const c10::Error& error) {
    status = absl::InternalError(absl::StrCat("sampling failed: ", error.what_without_backtrace()));
  }
  model.train(was_training);
  if (!status.ok()) return status;
  return torch::stack(chunks, 1);
}

}  // namespace

absl::StatusOr<torch::Tensor> SampleChunks(const Sampler& sampler, DenoiserImpl& model,
                                           int64_t batch, int64_t horizon, int64_t state_dim,
                                           const ChunkedPlan& plan, torch::Generator& generator,
                                           const SampleHooks& extra) {
  const int64_t n = model.neighbour_overlap(), k = plan.chunks;
  if (n < 1) {
    return absl::InvalidArgumentError(
        "sample.chunks: the model reads no neighbours (model.neighbour_overlap is 0)");
  }
  if (k < 2) {
    return absl::InvalidArgumentError(absl::StrCat("sample.chunks: must be >= 2, got ", k));
  }
  Inpainting inpainting;  // [batch, K, H, D]; in parallel, row b·K + c is chunk c of plan b.
  if (plan.inpaint_endpoints) {
    inpainting.mask = torch::zeros({batch, k, horizon, state_dim}, torch::kBool);
    torch::Tensor prior = torch::zeros({batch, k, horizon, state_dim});
    inpainting.mask.select(1, 0).select(1, 0).fill_(true);
    prior.select(1, 0).select(1, 0).copy_(plan.start);
    if (plan.goal.defined()) {
      inpainting.mask.select(1, k - 1).select(1, horizon - 1).fill_(true);
      prior.select(1, k - 1).select(1, horizon - 1).copy_(plan.goal);
    }
    inpainting.prior = prior;
  }
  if (plan.schedule == ChunkSchedule::kInterleaved) {
    if (extra.on_step || extra.condition_of || extra.gradients) {
      return absl::InvalidArgumentError(
          "sample.chunk_schedule: the interleaved schedule takes no sampler hooks (the "
          "receptive-field analysis samples in parallel)");
    }
    return SampleInterleaved(sampler, model, batch, horizon, state_dim, plan, inpainting,
                             generator);
  }
  if (inpainting.mask.defined()) {
    inpainting.mask = inpainting.mask.view({batch * k, horizon, state_dim});
    inpainting.prior = inpainting.prior.view({batch * k, horizon, state_dim});
  }
  const std::vector<NoiseLevel>& levels = sampler.levels();
  SampleHooks hooks = extra;
  hooks.condition_of = [&](const torch::Tensor& x_t, int64_t level) {
    const torch::Tensor x = x_t.view({batch, k, horizon, state_dim});
    const auto noised = [&](const torch::Tensor& state) {  // [batch, D] → [batch, 1, N, D]
      return NoisedRepeat(state, n, levels[level], generator).unsqueeze(1);
    };
    const torch::Tensor last = x.slice(2, horizon - n);  // [batch, K, N, D]
    const torch::Tensor first = x.slice(2, 0, n);
    const torch::Tensor previous = torch::cat({noised(plan.start), last.slice(1, 0, k - 1)}, 1);
    const torch::Tensor next = torch::cat(
        {first.slice(1, 1), plan.goal.defined() ? noised(plan.goal) : last.slice(1, k - 1)}, 1);
    return torch::cat({previous, next}, 2).reshape({batch * k, 2 * n, state_dim});
  };
  absl::StatusOr<torch::Tensor> x =
      sampler.Sample(model, batch * k, horizon, state_dim, inpainting, hooks, generator);
  if (!x.ok()) return x.status();
  return x->view({batch, k, horizon, state_dim});
}

torch::Tensor BlendChunks(const torch::Tensor& chunks, int64_t overlap, double beta) {
  const int64_t k = chunks.size(1), h = chunks.size(2), n = overlap;
  std::vector<double> w(n, 1.0);
  for (int64_t i = 0; n > 1 && i < n; ++i) {
    w[i] = (std::exp(-beta * i / (n - 1)) - std::exp(-beta)) / (1 - std::exp(-beta));
  }
  const torch::Tensor weights =
      torch::tensor(std::vector<float>(w.begin(), w.end())).view({1, n, 1});
  std::vector<torch::Tensor> parts;
  for (int64_t c = 0; c < k; ++c) {
    const torch::Tensor chunk = chunks.select(1, c);
    if (c > 0) {
      parts.push_back(weights * chunks.select(1, c - 1).slice(1, h - n) +
                      (1 - weights) * chunk.slice(1, 0, n));
    }
    parts.push_back(chunk.slice(1, c > 0 ? n : 0, c + 1 < k ? h - n : h));
  }
  return torch::cat(parts, 1);
}

}  // namespace stitchlab::planner
