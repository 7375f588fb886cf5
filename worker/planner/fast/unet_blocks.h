#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "worker/planner/fast/time_major_conv.h"
#include "worker/planner/torch.h"

// What the time-major U-Nets share (fast_unet.cc, Janner's; fast_chi_unet.cc, Chi's): conv
// blocks with their fused GroupNorm + Mish, the stride-2 downsampling and the
// transposed-convolution upsampling, the weights derived from parameters, and the level
// structure with its joint projection of the embedding. Each network says what a residual
// block does with its projection.
namespace stitchlab::planner::fast {

// A weight made from parameters: remade on every call under grad mode, where autograd must see
// it, and without grad mode kept until a source parameter's storage or version changes.
class DerivedWeight {
 public:
  // `make` () → the weight, from `sources`.
  template <typename Make>
  torch::Tensor Get(const std::vector<torch::Tensor>& sources, const Make& make) {
    if (torch::GradMode::is_enabled()) return make();
    std::lock_guard<std::mutex> lock(mutex_);
    if (!value_.defined() || !MadeFrom(sources)) {
      // Made as an ordinary tensor even in inference mode: the packed weights read its version.
      c10::InferenceMode ordinary(false);
      torch::NoGradGuard no_grad;
      value_ = make();
      key_.clear();
      for (const torch::Tensor& source : sources) {
        key_.emplace_back(source.data_ptr(), source._version());
      }
    }
    return value_;
  }

 private:
  bool MadeFrom(const std::vector<torch::Tensor>& sources) const;

  std::mutex mutex_;
  std::vector<std::pair<const void*, uint32_t>> key_;  // guarded by mutex_
  torch::Tensor value_;                                // guarded by mutex_
};

// GroupNorm → Mish (→ × scale[b, c]) (→ + add[b, c]) on y [B, L, C] float32 contiguous, one
// autograd node under grad mode. `scale` and `add` [B, C] may be undefined (no such term).
torch::Tensor GroupNormMish(const torch::Tensor& y, const torch::Tensor& gain,
                            const torch::Tensor& beta, const torch::Tensor& scale,
                            const torch::Tensor& add, int64_t groups);

// conv (zero padding k/2) → GroupNorm → Mish (→ × scale) (→ + add): CleanDiffuser's conv block.
struct ConvBlock {
  torch::Tensor weight, bias, gain, beta;
  int64_t groups = 1;
  TimeMajorConv conv;

  // weight [out, in, k] of the convolution; gain and beta of the GroupNorm.
  static ConvBlock Of(const torch::Tensor& weight, const torch::Tensor& bias,
                      const torch::Tensor& gain, const torch::Tensor& beta);

  torch::Tensor operator()(const torch::Tensor& x, const torch::Tensor& scale = {},
                           const torch::Tensor& add = {}) {
    return GroupNormMish(conv(x, weight, bias), gain, beta, scale, add, groups);
  }
};

// Conv1d(C, C, 3, stride 2, padding 1), as the U-Nets build it.
struct Downsample {
  torch::Tensor weight, bias;
  TimeMajorConv conv{ConvGeometry{3, 2, 1, 1}};

  torch::Tensor operator()(const torch::Tensor& x) { return conv(x, weight, bias); }
};

// ConvTranspose1d(kernel 4, stride 2, padding 1) with weight w [in, out, 4] as one stride-1
// kernel-3 convolution to 2·out channels, the even and the odd output positions:
// y[2m] = w₁·x[m] + w₃·x[m − 1] and y[2m + 1] = w₂·x[m] + w₀·x[m + 1]. Time-major, row m of
// its output is y[2m] then y[2m + 1]: the doubled horizon is a view.
struct Upsample {
  torch::Tensor weight, bias;
  TimeMajorConv conv{ConvGeometry{3, 1, 1, 1}};
  DerivedWeight phase_weight, phase_bias;

  torch::Tensor operator()(const torch::Tensor& x);
};

// A residual block's pieces: two conv blocks, its slice of the network's joint projection of
// the embedding, and when its widths differ the 1×1 convolution of its input. What the
// projection does to the blocks is the network's (a time bias, a FiLM).
struct ResidualParts {
  ConvBlock block1, block2;
  torch::Tensor projection_weight, projection_bias;  // its own Linear, rows of the joint one
  torch::Tensor residual_weight, residual_bias;      // undefined when in == out
  int64_t offset = 0;  // its projection's first column in the joint projection

  // projections [B, ΣP] → this block's [B, P] columns.
  torch::Tensor ProjectionOf(const torch::Tensor& projections) const {
    return projections.narrow(1, offset, projection_weight.size(0));
  }
  // x, or its 1×1 convolution when the widths differ.
  torch::Tensor Skip(const torch::Tensor& x) const;
};

// A module's parameters by name, as `named_parameters(true)` gives them.
using NamedParameters = torch::OrderedDict<std::string, torch::Tensor>;

// The time-major U-Net levels of a module built by models/unet_levels.h and its final block,
// sharing the module's parameters, with every residual block's projection as one matrix
// product. Built once with the module; autograd nodes keep pointers to its convolution layers,
// so it must not move.
class TimeMajorLevels {
 public:
  // `block_of(named, prefix)`: the conv block whose parameter names begin with prefix ("block1."
  // and "block2." of a residual block, "" of the final Sequential); `projection`: the name of a
  // residual block's Linear of the embedding; `final_out`: the final Sequential's closing 1×1
  // convolution.
  template <typename Block, typename BlockOf>
  TimeMajorLevels(const std::vector<Block>& down, const std::vector<Block>& mid,
                  const std::vector<Block>& up, const std::vector<torch::nn::Conv1d>& downsamples,
                  const std::vector<torch::nn::ConvTranspose1d>& upsamples,
                  torch::nn::Sequential& final, const std::string& projection,
                  const std::string& final_out, const BlockOf& block_of) {
    for (auto [from, to] : {std::pair{&down, &down_}, {&mid, &mid_}, {&up, &up_}}) {
      for (const Block& block : *from) {
        NamedParameters named = block->named_parameters(true);
        to->push_back(
            Parts(named, projection, block_of(named, "block1."), block_of(named, "block2.")));
      }
    }
    TakeResampling(downsamples, upsamples);
    NamedParameters named = final->named_parameters(true);
    final_block_ = std::make_unique<ConvBlock>(block_of(named, ""));
    final_weight_ = named[final_out + ".weight"];
    final_bias_ = named[final_out + ".bias"];
  }

  // Every block's Linear of `input` [B, E] at once, [B, ΣP]: the same products as block by
  // block (the joint weights are made once per parameter change without grad mode).
  torch::Tensor Projections(const torch::Tensor& input);

  // h [B, H, D] → [B, H, state_dim]: the levels as UNetLevels::Run, each residual block by
  // `residual(parts, h, projections)` (parts: ResidualParts&, whose conv layers it runs), then
  // the final block and its 1×1 convolution.
  template <typename Residual>
  torch::Tensor Run(torch::Tensor h, const torch::Tensor& projections, const Residual& residual) {
    std::vector<torch::Tensor> skips;
    for (size_t level = 0; 2 * level < down_.size(); ++level) {
      h = residual(down_[2 * level], h, projections);
      h = residual(down_[2 * level + 1], h, projections);
      skips.push_back(h);
      if (level < downsamples_.size()) h = downsamples_[level](h);
    }
    h = residual(mid_[1], residual(mid_[0], h, projections), projections);
    for (size_t i = 0; i < upsamples_.size(); ++i) {
      h = torch::cat({h, skips.back()}, 2);
      skips.pop_back();
      h = residual(up_[2 * i], h, projections);
      h = residual(up_[2 * i + 1], h, projections);
      h = (*upsamples_[i])(h);
    }
    return Final(h);
  }

 private:
  ResidualParts Parts(NamedParameters& named, const std::string& projection, ConvBlock block1,
                      ConvBlock block2);
  void TakeResampling(const std::vector<torch::nn::Conv1d>& downsamples,
                      const std::vector<torch::nn::ConvTranspose1d>& upsamples);
  torch::Tensor Final(const torch::Tensor& h);

  std::vector<ResidualParts> down_, mid_, up_;  // pairs per level, as the module's blocks
  std::vector<Downsample> downsamples_;
  std::vector<std::unique_ptr<Upsample>> upsamples_;
  std::vector<torch::Tensor> projection_weights_, projection_biases_;  // in offset order
  DerivedWeight joint_weight_, joint_bias_;
  std::unique_ptr<ConvBlock> final_block_;
  torch::Tensor final_weight_, final_bias_;  // the closing 1×1 convolution
};

}  // namespace stitchlab::planner::fast
