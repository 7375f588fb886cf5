#include "worker/planner/fast/fast_unet.h"

#include <string>
#include <utility>
#include <vector>

#include "worker/planner/fast/unet_blocks.h"
#include "worker/planner/models/layers.h"
#include "worker/planner/models/time_embedding.h"

namespace stitchlab::planner {
namespace {

using fast::ConvBlock;
using fast::DerivedWeight;
using fast::Downsample;
using fast::Upsample;

struct Residual {
  ConvBlock block1, block2;
  torch::Tensor emb_weight, emb_bias, residual_weight, residual_bias;  // residual: if in ≠ out
  int64_t emb_offset = 0;  // its projection's first column in the joint projection

  // `projections` [B, ΣC]: every block's time-embedding projection, from one matrix product.
  torch::Tensor operator()(const torch::Tensor& x, const torch::Tensor& projections) {
    const torch::Tensor e = projections.narrow(1, emb_offset, emb_weight.size(0)).contiguous();
    const torch::Tensor out = block2(block1(x, {}, e));
    if (!residual_weight.defined()) return out + x;
    return out + Float32(torch::linear(x, residual_weight.squeeze(2), residual_bias));
  }
};

// The Sequential{Conv1d, GroupNorm, Mish} whose parameter names begin with `prefix`.
ConvBlock BlockOf(torch::OrderedDict<std::string, torch::Tensor>& named,
                  const std::string& prefix) {
  return ConvBlock::Of(named[prefix + "0.weight"], named[prefix + "0.bias"],
                       named[prefix + "1.weight"], named[prefix + "1.bias"]);
}

std::vector<Residual> ResidualsOf(const std::vector<UNetResidualBlock>& blocks,
                                  int64_t& emb_offset) {
  std::vector<Residual> out;
  for (const UNetResidualBlock& block : blocks) {
    auto named = block->named_parameters(true);
    Residual p{BlockOf(named, "block1."),
               BlockOf(named, "block2."),
               named["emb_linear.weight"],
               named["emb_linear.bias"],
               torch::Tensor(),
               torch::Tensor(),
               emb_offset};
    emb_offset += p.emb_weight.size(0);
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
struct FastUNetImpl::Layers {
  std::vector<Residual> down, mid, up;  // pairs per level, as UNetImpl's blocks
  std::vector<Downsample> downsamples;
  std::vector<std::unique_ptr<Upsample>> upsamples;
  std::unique_ptr<ConvBlock> final_block;
  torch::Tensor final_weight, final_bias;              // the closing 1×1 convolution
  std::vector<torch::Tensor> emb_weights, emb_biases;  // every block's, in emb_offset order
  DerivedWeight joint_emb_weight, joint_emb_bias;
};

FastUNetImpl::FastUNetImpl(const UNetOptions& options, int64_t state_dim)
    : UNetImpl(options, state_dim), layers_(std::make_unique<Layers>()) {
  Layers& l = *layers_;
  int64_t emb_offset = 0;
  l.down = ResidualsOf(down_blocks_, emb_offset);
  l.mid = ResidualsOf(mid_blocks_, emb_offset);
  l.up = ResidualsOf(up_blocks_, emb_offset);
  for (const std::vector<Residual>* blocks : {&l.down, &l.mid, &l.up}) {
    for (const Residual& p : *blocks) {
      l.emb_weights.push_back(p.emb_weight);
      l.emb_biases.push_back(p.emb_bias);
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
  l.final_weight = named["3.weight"];
  l.final_bias = named["3.bias"];
}

FastUNetImpl::~FastUNetImpl() = default;

torch::Tensor FastUNetImpl::forward(const torch::Tensor& x, const torch::Tensor& t) {
  Layers& l = *layers_;
  torch::Tensor emb =
      SinusoidalEmbedding(t, options_.time_embedding_dim, options_.integer_time_embedding);
  emb = Float32(time_second_(Mish(time_first_(emb))));
  // Every block's Linear(Mish(emb)) at once: the same products as block by block.
  const torch::Tensor projections = Float32(torch::linear(
      Mish(emb), l.joint_emb_weight.Get(l.emb_weights, [&] { return torch::cat(l.emb_weights); }),
      l.joint_emb_bias.Get(l.emb_biases, [&] { return torch::cat(l.emb_biases); })));
  torch::Tensor h = Float32(StateFourierFeatures(x, options_.fourier_features));  // [B, H, D]
  std::vector<torch::Tensor> skips;
  for (size_t level = 0; level < options_.dim_mults.size(); ++level) {
    h = l.down[2 * level](h, projections);
    h = l.down[2 * level + 1](h, projections);
    skips.push_back(h);
    if (level < l.downsamples.size()) {
      h = l.downsamples[level](h);
    }
  }
  h = l.mid[1](l.mid[0](h, projections), projections);
  for (size_t i = 0; i < l.upsamples.size(); ++i) {
    h = torch::cat({h, skips.back()}, 2);
    skips.pop_back();
    h = l.up[2 * i](h, projections);
    h = l.up[2 * i + 1](h, projections);
    h = (*l.upsamples[i])(h);
  }
  h = (*l.final_block)(h);
  return Float32(torch::linear(h, l.final_weight.squeeze(2), l.final_bias));
}

}  // namespace stitchlab::planner
