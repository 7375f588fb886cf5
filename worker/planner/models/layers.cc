#include "worker/planner/models/layers.h"

#include <cmath>

namespace stitchlab::planner {

torch::Tensor StateFourierFeatures(const torch::Tensor& x, int64_t bands) {
  if (bands == 0) return x;
  // angle [batch, horizon, D, K] = π·k·x_d; sin and cos interleave per band.
  torch::Tensor k = torch::arange(1, bands + 1, x.options()) * M_PI;
  torch::Tensor angle = x.unsqueeze(-1) * k;
  torch::Tensor waves = torch::stack({angle.sin(), angle.cos()}, -1).flatten(2);
  return torch::cat({x, waves}, -1);
}

torch::nn::Conv1d SamePaddedConv1d(int64_t in, int64_t out, int64_t kernel, Padding padding) {
  auto options = torch::nn::Conv1dOptions(in, out, kernel).stride(1).padding((kernel - 1) / 2);
  switch (padding) {
    case Padding::kReplicate:
      options.padding_mode(torch::kReplicate);
      break;
    case Padding::kCircular:
      options.padding_mode(torch::kCircular);
      break;
    case Padding::kZeros:
      options.padding_mode(torch::kZeros);
      break;
  }
  return torch::nn::Conv1d(options);
}

torch::Tensor Mish(const torch::Tensor& x) { return torch::mish(Float32(x)); }

ChannelLayerNormImpl::ChannelLayerNormImpl(int64_t channels, double eps)
    : channels_(channels), eps_(eps) {
  gain_ = register_parameter("gain", torch::ones({channels}));
  bias_ = register_parameter("bias", torch::zeros({channels}));
}

torch::Tensor ChannelLayerNormImpl::forward(const torch::Tensor& x) {
  // The released (x − mean) / sqrt(var + eps) · g + b over the channel axis, as the fused
  // layer_norm of the time-major copy. Both copies are made contiguous: a strided result slows
  // every following op (measured: Eq-Net train steps/s 0.34 with views, 0.43 with the
  // unfused formula on [B, C, H], 0.53 like this; 2 threads, 256/15/10, batch 64).
  return torch::layer_norm(x.transpose(1, 2).contiguous(), {channels_}, gain_, bias_, eps_)
      .transpose(1, 2)
      .contiguous();
}

}  // namespace stitchlab::planner
