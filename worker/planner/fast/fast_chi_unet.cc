#include "worker/planner/fast/fast_chi_unet.h"

#include <string>
#include <utility>
#include <vector>

#include "worker/planner/fast/unet_blocks.h"
#include "worker/planner/models/layers.h"

namespace stitchlab::planner {
namespace {

using fast::ConvBlock;
using fast::DerivedWeight;
using fast::Downsample;
using fast::Upsample;

// Chi's residual block: block2(scale · block1(x) + bias) + x (or its 1×1 convolution), the
// FiLM applied in block1's fused pass.
struct Residual {
  ConvBlock block1, block2;
  torch::Tensor film_weight, film_bias, residual_weight, residual_bias;  // residual: if in ≠ out
  int64_t film_offset = 0;  // its FiLM's first column in the joint projection

  // `films` [B, Σ 2C]: every block's FiLM scale and bias, from one matrix product.
  torch::Tensor operator()(const torch::Tensor& x, const torch::Tensor& films) {
    const int64_t out = film_weight.size(0) / 2;
    const torch::Tensor scale = films.narrow(1, film_offset, out);
    const torch::Tensor bias = films.narrow(1, film_offset + out, out);
    const torch::Tensor h = block2(block1(x, scale, bias));
    if (!residual_weight.defined()) return h + x;
    return h + Float32(torch::linear(x, residual_weight.squeeze(2), residual_bias));
  }
};

// The Sequential{conv, float32, norm, mish} whose parameter names begin with `prefix`.
ConvBlock BlockOf(torch::OrderedDict<std::string, torch::Tensor>& named,
                  const std::string& prefix) {
  return ConvBlock::Of(named[prefix + "conv.weight"], named[prefix + "conv.bias"],
                       named[prefix + "norm.weight"], named[prefix + "norm.bias"]);
}

std::vector<Residual> ResidualsOf(const std::vector<ChiResidualBlock>& blocks,
                                  int64_t& film_offset) {
  std::vector<Residual> out;
  for (const ChiResidualBlock& block : blocks) {
    auto named = block->named_parameters(true);
    Residual p{BlockOf(named, "block1."),
               BlockOf(named, "block2."),
               named["film.weight"],
               named["film.bias"],
               torch::Tensor(),
               torch::Tensor(),
               film_offset};
    film_offset += p.film_weight.size(0);
    if (named.contains("residual.weight")) {
      p.residual_weight = named["residual.weight"];
      p.residual_bias = named["residual.bias"];
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

// Built once with the module; autograd nodes keep pointers to its convolution layers.
struct FastChiUNetImpl::Layers {
  std::vector<Residual> down, mid, up;  // pairs per level, as ChiUNetImpl's blocks
  std::vector<Downsample> downsamples;
  std::vector<std::unique_ptr<Upsample>> upsamples;
  std::unique_ptr<ConvBlock> final_block;
  torch::Tensor final_weight, final_bias;                // the closing 1×1 convolution
  std::vector<torch::Tensor> film_weights, film_biases;  // every block's, in film_offset order
  DerivedWeight joint_film_weight, joint_film_bias;
};

FastChiUNetImpl::FastChiUNetImpl(const ChiUNetOptions& options, int64_t state_dim)
    : ChiUNetImpl(options, state_dim), layers_(std::make_unique<Layers>()) {
  Layers& l = *layers_;
  int64_t film_offset = 0;
  l.down = ResidualsOf(down_blocks_, film_offset);
  l.mid = ResidualsOf(mid_blocks_, film_offset);
  l.up = ResidualsOf(up_blocks_, film_offset);
  for (const std::vector<Residual>* blocks : {&l.down, &l.mid, &l.up}) {
    for (const Residual& p : *blocks) {
      l.film_weights.push_back(p.film_weight);
      l.film_biases.push_back(p.film_bias);
    }
  }
  for (const torch::nn::Conv1d& conv : downsamples_) {
    TORCH_CHECK(conv->weight.size(2) == 3, "the U-Net's downsampling has kernel 3");
    l.downsamples.push_back(Downsample{conv->weight, conv->bias});
  }
  for (const torch::nn::ConvTranspose1d& conv : upsamples_) {
    l.upsamples.push_back(std::make_unique<Upsample>());
    l.upsamples.back()->weight = conv->weight;
    l.upsamples.back()->bias = conv->bias;
  }
  auto named = final_->named_parameters(true);
  l.final_block = std::make_unique<ConvBlock>(BlockOf(named, ""));
  l.final_weight = named["out.weight"];
  l.final_bias = named["out.bias"];
}

FastChiUNetImpl::~FastChiUNetImpl() = default;

torch::Tensor FastChiUNetImpl::Run(const torch::Tensor& x, const torch::Tensor& emb) {
  Layers& l = *layers_;
  // Every block's Linear(Mish(emb)) at once: the same products as block by block.
  const torch::Tensor films = Float32(torch::linear(
      Mish(emb),
      l.joint_film_weight.Get(l.film_weights, [&] { return torch::cat(l.film_weights); }),
      l.joint_film_bias.Get(l.film_biases, [&] { return torch::cat(l.film_biases); })));
  torch::Tensor h = Float32(StateFourierFeatures(x, options_.fourier_features));  // [B, H, D]
  std::vector<torch::Tensor> skips;
  for (size_t level = 0; level < options_.dim_mults.size(); ++level) {
    h = l.down[2 * level](h, films);
    h = l.down[2 * level + 1](h, films);
    skips.push_back(h);
    if (level < l.downsamples.size()) h = l.downsamples[level](h);
  }
  h = l.mid[1](l.mid[0](h, films), films);
  for (size_t i = 0; i < l.upsamples.size(); ++i) {
    h = torch::cat({h, skips.back()}, 2);
    skips.pop_back();
    h = l.up[2 * i](h, films);
    h = l.up[2 * i + 1](h, films);
    h = (*l.upsamples[i])(h);
  }
  h = (*l.final_block)(h);
  return Float32(torch::linear(h, l.final_weight.squeeze(2), l.final_bias));
}

}  // namespace stitchlab::planner
