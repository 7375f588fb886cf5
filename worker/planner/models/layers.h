#pragma once

#include <cstdint>

#include "worker/planner/torch.h"

namespace stitchlab::planner {

// How a convolution extends the sequence at its ends ("same" padding of (k − 1) / 2 each side).
enum class Padding {
  kReplicate,  // repeat the edge state (the paper's Eq-Net).
  kCircular,   // wrap around: exact equivariance to circular shifts.
  kZeros,      // zero padding (the U-Net's convolutions).
};

// A stride-1 Conv1d over [batch, in, horizon] whose output keeps the horizon: kernel `kernel`
// (odd) with (kernel − 1) / 2 padding of `padding`'s mode each side.
torch::nn::Conv1d SamePaddedConv1d(int64_t in, int64_t out, int64_t kernel, Padding padding);

// Mish, in float32 whatever the input's dtype: under BF16 compute (planner/precision.h) linear
// layers and convolutions return bfloat16, and LibTorch 1.13 has no BF16 Mish on the CPU.
torch::Tensor Mish(const torch::Tensor& x);

// The output of a layer that BF16 compute may have run in bfloat16, back in float32 (the same
// tensor when it already is): normalisations and activations stay float32.
inline torch::Tensor Float32(const torch::Tensor& x) { return x.to(torch::kFloat32); }

// x [batch, horizon, D] → [batch, horizon, D·(1 + 2K)]: x, then for each coordinate d the
// pairs sin(πk·x_d), cos(πk·x_d) for k = 1..K (a Fourier basis on the normalised range [-1, 1]).
// Pointwise in time, so it commutes with time shifts. K = 0 returns x.
torch::Tensor StateFourierFeatures(const torch::Tensor& x, int64_t bands);

// LayerNorm across channels at each time step of x [batch, channels, horizon] (biased variance,
// eps inside the square root), with a per-channel gain (init 1) and bias (init 0): the released
// Eq-Net's LayerNorm. Stateless in forward; one thread at a time, as any module.
class ChannelLayerNormImpl : public torch::nn::Module {
 public:
  explicit ChannelLayerNormImpl(int64_t channels, double eps = 1e-5);
  torch::Tensor forward(const torch::Tensor& x);

 private:
  int64_t channels_;
  double eps_;
  torch::Tensor gain_, bias_;
};
TORCH_MODULE(ChannelLayerNorm);

}  // namespace stitchlab::planner
