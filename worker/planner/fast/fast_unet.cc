#include "worker/planner/fast/fast_unet.h"

#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "worker/planner/fast/buffers.h"
#include "worker/planner/fast/fused_ops.h"
#include "worker/planner/fast/time_major_conv.h"
#include "worker/planner/models/layers.h"
#include "worker/planner/models/time_embedding.h"

namespace stitchlab::planner {
namespace {

using fast::ConvGeometry;
using fast::Data;
using fast::Empty;
using fast::TimeMajorConv;

constexpr float kGroupNormEps = 1e-5f;  // torch::nn::GroupNorm's default.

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
  bool MadeFrom(const std::vector<torch::Tensor>& sources) const {
    if (sources.size() != key_.size()) return false;
    for (size_t i = 0; i < sources.size(); ++i) {
      if (key_[i] !=
          std::make_pair<const void*, uint32_t>(sources[i].data_ptr(), sources[i]._version())) {
        return false;
      }
    }
    return true;
  }

  std::mutex mutex_;
  std::vector<std::pair<const void*, uint32_t>> key_;  // guarded by mutex_
  torch::Tensor value_;                                // guarded by mutex_
};

// The forward of GroupNorm → Mish (→ + e[b, c]) on y [B, L, C] float32 contiguous; `e` is
// empty (numel 0) without a time term. mean and rstd are what the backward reads.
struct GroupNormMishResult {
  torch::Tensor out, mean, rstd;
};
GroupNormMishResult GroupNormMishForward(const torch::Tensor& y, const torch::Tensor& gain,
                                         const torch::Tensor& beta, const torch::Tensor& e,
                                         int64_t groups) {
  const int64_t b = y.size(0), l = y.size(1), c = y.size(2);
  GroupNormMishResult r{torch::empty_like(y), Empty({b * groups}), Empty({b * groups})};
  fast::GroupNormMishForward(Data<float>(y), b, l, c, groups, Data<float>(gain), Data<float>(beta),
                             kGroupNormEps, e.numel() > 0 ? Data<float>(e) : nullptr,
                             Data<float>(r.out), Data<float>(r.mean), Data<float>(r.rstd));
  return r;
}

// GroupNorm → Mish (→ + e) as one autograd node. Without a time term `e` is empty (numel 0):
// autograd's apply cannot take an undefined tensor.
class GroupNormMishFunction : public torch::autograd::Function<GroupNormMishFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& y,
                               const torch::Tensor& gain, const torch::Tensor& beta,
                               const torch::Tensor& e, int64_t groups) {
    GroupNormMishResult r = GroupNormMishForward(y, gain, beta, e, groups);
    ctx->save_for_backward({y, gain, beta});
    ctx->saved_data["mean"] = r.mean;
    ctx->saved_data["rstd"] = r.rstd;
    ctx->saved_data["groups"] = groups;
    ctx->saved_data["has_e"] = e.numel() > 0;
    return r.out;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor &y = saved[0], &gain = saved[1], &beta = saved[2];
    const torch::Tensor grad_out = Float32(grads[0]).contiguous();
    const int64_t b = y.size(0), l = y.size(1), c = y.size(2);
    const int64_t groups = ctx->saved_data["groups"].toInt();
    torch::Tensor grad_y = torch::empty_like(y), grad_gain = torch::empty_like(gain),
                  grad_beta = torch::empty_like(beta), grad_e;
    if (ctx->saved_data["has_e"].toBool()) grad_e = Empty({b, c});
    fast::GroupNormMishBackward(Data<float>(grad_out), Data<float>(y), b, l, c, groups,
                                Data<float>(ctx->saved_data["mean"].toTensor()),
                                Data<float>(ctx->saved_data["rstd"].toTensor()), Data<float>(gain),
                                Data<float>(beta), Data<float>(grad_y), Data<float>(grad_gain),
                                Data<float>(grad_beta),
                                grad_e.defined() ? Data<float>(grad_e) : nullptr);
    return {grad_y, grad_gain, grad_beta, grad_e, torch::Tensor()};
  }
};

// `e` undefined: no time term.
torch::Tensor GroupNormMish(const torch::Tensor& y, const torch::Tensor& gain,
                            const torch::Tensor& beta, const torch::Tensor& e, int64_t groups) {
  const torch::Tensor time_term = e.defined() ? e : torch::empty({0});
  if (torch::GradMode::is_enabled() && (y.requires_grad() || gain.requires_grad() ||
                                        beta.requires_grad() || time_term.requires_grad())) {
    return GroupNormMishFunction::apply(y, gain, beta, time_term, groups);
  }
  return GroupNormMishForward(y, gain, beta, time_term, groups).out;
}

// conv (zero padding k/2) → GroupNorm → Mish (→ + e): CleanDiffuser's conv block.
struct ConvBlock {
  torch::Tensor weight, bias, gain, beta;
  int64_t groups = 1;
  TimeMajorConv conv;

  torch::Tensor operator()(const torch::Tensor& x, const torch::Tensor& e = {}) {
    return GroupNormMish(conv(x, weight, bias), gain, beta, e, groups);
  }
};

struct Residual {
  ConvBlock block1, block2;
  torch::Tensor emb_weight, emb_bias, residual_weight, residual_bias;  // residual: if in ≠ out
  int64_t emb_offset = 0;  // its projection's first column in the joint projection

  // `projections` [B, ΣC]: every block's time-embedding projection, from one matrix product.
  torch::Tensor operator()(const torch::Tensor& x, const torch::Tensor& projections) {
    const torch::Tensor e = projections.narrow(1, emb_offset, emb_weight.size(0)).contiguous();
    const torch::Tensor out = block2(block1(x, e));
    if (!residual_weight.defined()) return out + x;
    return out + Float32(torch::linear(x, residual_weight.squeeze(2), residual_bias));
  }
};

// Conv1d(C, C, 3, stride 2, padding 1), as the U-Net builds it.
struct Downsample {
  torch::Tensor weight, bias;
  TimeMajorConv conv{ConvGeometry{3, 2, 1, 1}};
};

// ConvTranspose1d(kernel 4, stride 2, padding 1) with weight w [in, out, 4] as one stride-1
// kernel-3 convolution to 2·out channels, the even and the odd output positions:
// y[2m] = w₁·x[m] + w₃·x[m − 1] and y[2m + 1] = w₂·x[m] + w₀·x[m + 1]. Time-major, row m of
// its output is y[2m] then y[2m + 1]: the doubled horizon is a view.
struct Upsample {
  torch::Tensor weight, bias;
  TimeMajorConv conv{ConvGeometry{3, 1, 1, 1}};
  DerivedWeight phase_weight, phase_bias;

  torch::Tensor operator()(const torch::Tensor& x) {
    const torch::Tensor w = phase_weight.Get({weight}, [this] {
      const torch::Tensor taps = weight.permute({1, 0, 2});  // [out, in, 4]
      const torch::Tensor none = torch::zeros_like(taps.select(2, 0));
      const torch::Tensor even = torch::stack({taps.select(2, 3), taps.select(2, 1), none}, 2);
      const torch::Tensor odd = torch::stack({none, taps.select(2, 2), taps.select(2, 0)}, 2);
      return torch::cat({even, odd});
    });
    const torch::Tensor b = phase_bias.Get({bias}, [this] { return torch::cat({bias, bias}); });
    return conv(x, w, b).view({x.size(0), 2 * x.size(1), weight.size(1)});
  }
};

// The Sequential{Conv1d, GroupNorm, Mish} whose parameter names begin with `prefix`.
ConvBlock BlockOf(torch::OrderedDict<std::string, torch::Tensor>& named,
                  const std::string& prefix) {
  const torch::Tensor weight = named[prefix + "0.weight"];
  const int64_t k = weight.size(2);
  return ConvBlock{weight,
                   named[prefix + "0.bias"],
                   named[prefix + "1.weight"],
                   named[prefix + "1.bias"],
                   UNetGroups(weight.size(0)),
                   TimeMajorConv(ConvGeometry{k, 1, k / 2, k / 2})};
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
      Downsample& down = l.downsamples[level];
      h = down.conv(h, down.weight, down.bias);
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
