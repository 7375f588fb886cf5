#include "worker/planner/models/eqnet.h"

#include <cmath>
#include <string>

namespace stitchlab::planner {

torch::Tensor ReleasedPositionalEncoding(int64_t channels, int64_t horizon) {
  auto options = torch::TensorOptions().dtype(torch::kFloat64);
  torch::Tensor c = torch::arange(channels, options).unsqueeze(1);
  torch::Tensor h = torch::arange(horizon, options).unsqueeze(0);
  torch::Tensor angle = c / torch::pow(1000.0, 2.0 * h / static_cast<double>(horizon));
  torch::Tensor even_h = (torch::arange(horizon) % 2 == 0).unsqueeze(0);
  torch::Tensor p = torch::where(even_h, angle.sin(), angle.cos());
  p.index_put_({0}, 0.0);
  return p.to(torch::kFloat32);
}

torch::Tensor StandardPositionalEncoding(int64_t channels, int64_t horizon) {
  auto options = torch::TensorOptions().dtype(torch::kFloat64);
  torch::Tensor pair = torch::floor(torch::arange(channels, options) / 2.0).unsqueeze(1);
  torch::Tensor h = torch::arange(horizon, options).unsqueeze(0);
  torch::Tensor angle = h / torch::pow(10000.0, 2.0 * pair / static_cast<double>(channels));
  torch::Tensor even_c = (torch::arange(channels) % 2 == 0).unsqueeze(1);
  return torch::where(even_c, angle.sin(), angle.cos()).to(torch::kFloat32);
}

std::vector<int64_t> EqNetKernels(const EqNetOptions& options) {
  std::vector<int64_t> kernels = {options.base_kernel};
  int64_t kernel = options.base_kernel;
  for (int64_t i = 1; i <= options.depth; ++i) {
    kernel = options.base_kernel + 2 * (i / options.kernel_expansion_rate);
    kernels.push_back(kernel);
  }
  kernels.push_back(kernel);
  return kernels;
}

EqNetBlockImpl::EqNetBlockImpl(int64_t in, int64_t out, int64_t kernel, int64_t emb_dim,
                               Padding padding, bool final_block)
    : skip_(in == out), final_block_(final_block) {
  conv1_ = register_module("conv1", SamePaddedConv1d(in, out, kernel, padding));
  conv2_ = register_module("conv2", SamePaddedConv1d(out, out, kernel, padding));
  emb_linear_ = register_module("emb_linear", torch::nn::Linear(emb_dim, out));
  if (final_block_) {
    scale_ = register_parameter("scale", torch::randn({1}));
    bias_ = register_parameter("bias", torch::randn({1}));
  } else {
    norm1_ = register_module("norm1", ChannelLayerNorm(out));
    norm2_ = register_module("norm2", ChannelLayerNorm(out));
  }
}

torch::Tensor EqNetBlockImpl::forward(const torch::Tensor& x, const torch::Tensor& emb) {
  torch::Tensor out = Float32(conv1_(x));
  if (!final_block_) out = Mish(norm1_(out));
  out = out + Float32(emb_linear_(Mish(emb))).unsqueeze(-1);
  out = Float32(conv2_(out));
  out = final_block_ ? out * scale_ + bias_ : Mish(norm2_(out));
  return skip_ ? out + x : out;
}

EqNetImpl::EqNetImpl(const EqNetOptions& options, int64_t state_dim) : options_(options) {
  const int64_t e = options.time_embedding_dim;
  time_mlp_ = register_module("time_mlp", TimeMlp(e, options.integer_time_embedding));
  const std::vector<int64_t> kernels = EqNetKernels(options);
  receptive_field_ = 1;
  for (size_t i = 0; i < kernels.size(); ++i) {
    const bool first = i == 0, last = i + 1 == kernels.size();
    const int64_t in = first ? state_dim * (1 + 2 * options.fourier_features) : options.channels;
    const int64_t out = last ? state_dim : options.channels;
    blocks_.push_back(register_module("block" + std::to_string(i),
                                      EqNetBlock(in, out, kernels[i], e, options.padding, last)));
    receptive_field_ += 2 * (kernels[i] - 1);
  }
}

torch::Tensor EqNetImpl::forward(const torch::Tensor& x, const torch::Tensor& t) {
  const torch::Tensor emb = time_mlp_(t);
  torch::Tensor h = StateFourierFeatures(x, options_.fourier_features).permute({0, 2, 1});
  for (size_t i = 0; i < blocks_.size(); ++i) {
    if (i == 1 && options_.positional_encoding != PositionalEncoding::kNone) {
      const int64_t horizon = h.size(2);
      torch::Tensor p = options_.positional_encoding == PositionalEncoding::kReleased
                            ? ReleasedPositionalEncoding(options_.channels, horizon)
                            : StandardPositionalEncoding(options_.channels, horizon);
      h = h + p.to(h.options()).unsqueeze(0);
    }
    h = blocks_[i](h, emb);
  }
  return h.permute({0, 2, 1});
}

}  // namespace stitchlab::planner
