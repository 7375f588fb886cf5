#pragma once

#include "worker/planner/torch.h"

namespace stitchlab::planner {

// Sinusoidal embedding of diffusion times t [batch] → [batch, dim]: half sines, half cosines of
// t · 10000^(−i/(dim/2 − 1)) (CleanDiffuser's SinusoidalEmbedding). With `integer_frequencies`
// the frequencies are truncated to integers first, reproducing the reference's discrete-form
// defect (its issue #54: only the 1 rad/step component survives). `dim` must be even.
torch::Tensor SinusoidalEmbedding(const torch::Tensor& t, int64_t dim, bool integer_frequencies);

// Positional embedding of t [batch] → [batch, dim]: half cosines, half sines of
// t · 10000^(−i/(dim/2)), i = 0 … dim/2 − 1 (CleanDiffuser's PositionalEmbedding, which its
// ChiUNet1d uses). `dim` must be even.
torch::Tensor PositionalEmbedding(const torch::Tensor& t, int64_t dim);

// Sinusoidal embedding → Linear(E, 4E) → Mish → Linear(4E, E).
class TimeMlpImpl : public torch::nn::Module {
 public:
  TimeMlpImpl(int64_t dim, bool integer_frequencies);
  torch::Tensor forward(const torch::Tensor& t);

 private:
  int64_t dim_;
  bool integer_frequencies_;
  torch::nn::Linear first_{nullptr}, second_{nullptr};
};
TORCH_MODULE(TimeMlp);

}  // namespace stitchlab::planner
