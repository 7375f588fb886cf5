#include "worker/planner/diffusion/chunked.h"

#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"

namespace stitchlab::planner {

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
  // Chunk c of plan b is row b·K + c of the batch.
  Inpainting inpainting;
  if (plan.inpaint_endpoints) {
    inpainting.mask = torch::zeros({batch, k, horizon, state_dim}, torch::kBool);
    torch::Tensor prior = torch::zeros({batch, k, horizon, state_dim});
    inpainting.mask.select(1, 0).select(1, 0).fill_(true);
    prior.select(1, 0).select(1, 0).copy_(plan.start);
    if (plan.goal.defined()) {
      inpainting.mask.select(1, k - 1).select(1, horizon - 1).fill_(true);
      prior.select(1, k - 1).select(1, horizon - 1).copy_(plan.goal);
    }
    inpainting.mask = inpainting.mask.view({batch * k, horizon, state_dim});
    inpainting.prior = prior.view({batch * k, horizon, state_dim});
  }
  const std::vector<NoiseLevel>& levels = sampler.levels();
  SampleHooks hooks = extra;
  hooks.condition_of = [&](const torch::Tensor& x_t, int64_t level) {
    const torch::Tensor x = x_t.view({batch, k, horizon, state_dim});
    const auto noised = [&](const torch::Tensor& state) {  // [batch, D] → [batch, 1, N, D]
      const torch::Tensor repeated =
          state.view({batch, 1, 1, state_dim}).expand({batch, 1, n, state_dim});
      return levels[level].alpha * repeated +
             levels[level].sigma * torch::randn(repeated.sizes(), generator, torch::kFloat32);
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
