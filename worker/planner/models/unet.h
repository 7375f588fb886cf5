#pragma once

#include <cstdint>
#include <vector>

#include "worker/planner/models/denoiser.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {

struct UNetOptions {
  int64_t model_dim = 64;
  // Per-level width multipliers of model_dim, not cumulative (CleanDiffuser's dim_mult (1,2,2,2)
  // is the cumulative-product notation of the same (1, 2, 4, 8)).
  std::vector<int64_t> dim_mults = {1, 2, 4, 8};
  int64_t kernel_size = 5;              // odd; of every residual block's convolutions.
  int64_t fourier_features = 0;         // K > 0: the input also carries StateFourierFeatures(x, K).
  int64_t time_embedding_dim = 64;      // E of the sinusoidal embedding, even.
  bool integer_time_embedding = false;  // the reference's defect (docs/spec.md §4).
};

// GroupNorm group count of CleanDiffuser's GroupNorm1d(dim, 8, 4): min(8, dim / 4), at least 1.
int64_t UNetGroups(int64_t channels);

// The U-Net's residual block on [batch, in, horizon] (CleanDiffuser's ResidualBlock):
// block1(x) + Linear(Mish(emb)) over time → block2, plus a 1×1 convolution of x when in ≠ out
// (x itself otherwise); a block is conv(k, zero padding) → GroupNorm → Mish.
class UNetResidualBlockImpl : public torch::nn::Module {
 public:
  UNetResidualBlockImpl(int64_t in, int64_t out, int64_t emb_dim, int64_t kernel);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& emb);

 private:
  torch::nn::Sequential block1_{nullptr}, block2_{nullptr};
  torch::nn::Linear emb_linear_{nullptr};
  torch::nn::Conv1d residual_{nullptr};  // null when in == out.
};
TORCH_MODULE(UNetResidualBlock);

// Janner's temporal U-Net (CleanDiffuser JannerUNet1d, no attention): widths model_dim·m per
// level; each level has 2 residual blocks then a stride-2 downsampling conv (k3) except the
// last; 2 middle blocks; the up path mirrors with channel-concatenated skips and transposed-conv
// (k4, stride 2) upsampling; final conv block (k5) + 1×1 conv to state_dim. Time embedding:
// sinusoidal(E) → Linear(E, 4·model_dim) → Mish → Linear(4·model_dim, model_dim).
// Shapes: x [batch, horizon, state_dim], t [batch] → [batch, horizon, state_dim]; horizon
// divisible by 2^(levels − 1). forward keeps no state; one thread at a time.
class UNetImpl : public DenoiserImpl {
 public:
  UNetImpl(const UNetOptions& options, int64_t state_dim);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& t) override;

 protected:  // read by FastUNetImpl (fast/fast_unet.h), which computes the same network.
  UNetOptions options_;
  torch::nn::Linear time_first_{nullptr}, time_second_{nullptr};
  std::vector<UNetResidualBlock> down_blocks_, mid_blocks_, up_blocks_;  // pairs per level.
  std::vector<torch::nn::Conv1d> downsamples_;
  std::vector<torch::nn::ConvTranspose1d> upsamples_;
  torch::nn::Sequential final_{nullptr};
};
TORCH_MODULE(UNet);

}  // namespace stitchlab::planner
