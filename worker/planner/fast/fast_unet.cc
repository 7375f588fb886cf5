#include "worker/planner/fast/fast_unet.h"

#include <string>

#include "worker/planner/fast/fused_ops.h"
#include "worker/planner/models/layers.h"
#include "worker/planner/models/time_embedding.h"

namespace stitchlab::planner {
namespace {

using ConvBlockParams = FastUNetImpl::ConvBlockParams;
using ResidualParams = FastUNetImpl::ResidualParams;

constexpr float kGroupNormEps = 1e-5f;  // torch::nn::GroupNorm's default.

// GroupNorm → Mish (→ + e[b, c]) on y [B, C, L] float32, as one autograd node. Without a time
// term `e` is empty (numel 0): autograd's apply cannot take an undefined tensor.
class GroupNormMishFunction : public torch::autograd::Function<GroupNormMishFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& y,
                               const torch::Tensor& gain, const torch::Tensor& beta,
                               const torch::Tensor& e, int64_t groups) {
    const int64_t b = y.size(0), c = y.size(1), l = y.size(2);
    torch::Tensor out = torch::empty_like(y);
    torch::Tensor mean = torch::empty({b * groups}), rstd = torch::empty({b * groups});
    fast::GroupNormMishForward(y.data_ptr<float>(), b, c, l, groups, gain.data_ptr<float>(),
                               beta.data_ptr<float>(), kGroupNormEps,
                               e.numel() > 0 ? e.data_ptr<float>() : nullptr, out.data_ptr<float>(),
                               mean.data_ptr<float>(), rstd.data_ptr<float>());
    ctx->save_for_backward({y, gain, beta});
    ctx->saved_data["mean"] = mean;
    ctx->saved_data["rstd"] = rstd;
    ctx->saved_data["groups"] = groups;
    ctx->saved_data["has_e"] = e.numel() > 0;
    return out;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor &y = saved[0], &gain = saved[1], &beta = saved[2];
    const torch::Tensor grad_out = grads[0].contiguous();
    const int64_t b = y.size(0), c = y.size(1), l = y.size(2);
    const int64_t groups = ctx->saved_data["groups"].toInt();
    torch::Tensor grad_y = torch::empty_like(y), grad_gain = torch::empty_like(gain),
                  grad_beta = torch::empty_like(beta), grad_e;
    if (ctx->saved_data["has_e"].toBool()) grad_e = torch::empty({b, c});
    fast::GroupNormMishBackward(
        grad_out.data_ptr<float>(), y.data_ptr<float>(), b, c, l, groups,
        ctx->saved_data["mean"].toTensor().data_ptr<float>(),
        ctx->saved_data["rstd"].toTensor().data_ptr<float>(), gain.data_ptr<float>(),
        beta.data_ptr<float>(), grad_y.data_ptr<float>(), grad_gain.data_ptr<float>(),
        grad_beta.data_ptr<float>(), grad_e.defined() ? grad_e.data_ptr<float>() : nullptr);
    return {grad_y, grad_gain, grad_beta, grad_e, torch::Tensor()};
  }
};

// conv (zero padding k/2) → GroupNorm → Mish (→ + e): CleanDiffuser's conv block.
torch::Tensor ConvBlock(const ConvBlockParams& p, const torch::Tensor& x,
                        const torch::Tensor& e = torch::empty({0})) {
  const int64_t k = p.weight.size(2);
  const torch::Tensor y = Float32(torch::conv1d(x, p.weight, p.bias, 1, k / 2)).contiguous();
  return GroupNormMishFunction::apply(y, p.gain, p.beta, e, p.groups);
}

// `projections` [B, ΣC]: every block's time-embedding projection, from one matrix product.
torch::Tensor Residual(const ResidualParams& p, const torch::Tensor& x,
                       const torch::Tensor& projections) {
  const int64_t c = p.emb_weight.size(0);
  const torch::Tensor e = projections.slice(1, p.emb_offset, p.emb_offset + c).contiguous();
  torch::Tensor out = ConvBlock(p.block2, ConvBlock(p.block1, x, e));
  return out + (p.residual_weight.defined()
                    ? Float32(torch::conv1d(x, p.residual_weight, p.residual_bias))
                    : x);
}

// ConvTranspose1d(kernel 4, stride 2, padding 1) with weight w [in, out, 4] as one stride-1
// kernel-3 convolution to 2·out channels, the even and the odd output positions:
// y[2m] = w₁·x[m] + w₃·x[m − 1] and y[2m + 1] = w₂·x[m] + w₀·x[m + 1]. LibTorch runs it on
// oneDNN, where its transposed convolution takes the slow path (slow_conv_transpose2d).
torch::Tensor UpsampleByPhases(const torch::Tensor& x, const torch::Tensor& w,
                               const torch::Tensor& b) {
  const torch::Tensor taps = w.permute({1, 0, 2});  // [out, in, 4]
  const torch::Tensor none = torch::zeros_like(taps.select(2, 0));
  const torch::Tensor even = torch::stack({taps.select(2, 3), taps.select(2, 1), none}, 2);
  const torch::Tensor odd = torch::stack({none, taps.select(2, 2), taps.select(2, 0)}, 2);
  const torch::Tensor y =
      torch::conv1d(x, torch::cat({even, odd}), torch::cat({b, b}), 1, 1);  // [B, 2·out, L]
  const int64_t batch = x.size(0), out = w.size(1), length = x.size(2);
  return y.view({batch, 2, out, length}).permute({0, 2, 3, 1}).reshape({batch, out, 2 * length});
}

ConvBlockParams BlockParams(torch::OrderedDict<std::string, torch::Tensor>& named,
                            const std::string& prefix, int64_t channels) {
  return {named[prefix + ".0.weight"], named[prefix + ".0.bias"], named[prefix + ".1.weight"],
          named[prefix + ".1.bias"], UNetGroups(channels)};
}

std::vector<ResidualParams> ResidualsOf(const std::vector<UNetResidualBlock>& blocks,
                                        int64_t& emb_offset) {
  std::vector<ResidualParams> out;
  for (const UNetResidualBlock& block : blocks) {
    auto named = block->named_parameters(true);
    ResidualParams p;
    p.block1 = BlockParams(named, "block1", named["block1.0.weight"].size(0));
    p.block2 = BlockParams(named, "block2", named["block2.0.weight"].size(0));
    p.emb_weight = named["emb_linear.weight"];
    p.emb_bias = named["emb_linear.bias"];
    p.emb_offset = emb_offset;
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

FastUNetImpl::FastUNetImpl(const UNetOptions& options, int64_t state_dim)
    : UNetImpl(options, state_dim) {
  int64_t emb_offset = 0;
  down_ = ResidualsOf(down_blocks_, emb_offset);
  mid_ = ResidualsOf(mid_blocks_, emb_offset);
  up_ = ResidualsOf(up_blocks_, emb_offset);
  for (const std::vector<ResidualParams>* blocks : {&down_, &mid_, &up_}) {
    for (const ResidualParams& p : *blocks) {
      emb_weights_.push_back(p.emb_weight);
      emb_biases_.push_back(p.emb_bias);
    }
  }
  auto named = final_->named_parameters(true);
  final_block_ = {named["0.weight"], named["0.bias"], named["1.weight"], named["1.bias"],
                  UNetGroups(options.model_dim)};
  final_weight_ = named["3.weight"];
  final_bias_ = named["3.bias"];
}

torch::Tensor FastUNetImpl::forward(const torch::Tensor& x, const torch::Tensor& t) {
  torch::Tensor emb =
      SinusoidalEmbedding(t, options_.time_embedding_dim, options_.integer_time_embedding);
  emb = Float32(time_second_(Mish(time_first_(emb))));
  // Every block's Linear(Mish(emb)) at once: the same products as block by block.
  const torch::Tensor projections =
      Float32(torch::linear(Mish(emb), torch::cat(emb_weights_), torch::cat(emb_biases_)));
  torch::Tensor h = StateFourierFeatures(x, options_.fourier_features).permute({0, 2, 1});
  std::vector<torch::Tensor> skips;
  for (size_t level = 0; level < options_.dim_mults.size(); ++level) {
    h = Residual(down_[2 * level], h, projections);
    h = Residual(down_[2 * level + 1], h, projections);
    skips.push_back(h);
    if (level < downsamples_.size()) h = downsamples_[level](h);
  }
  h = Residual(mid_[1], Residual(mid_[0], h, projections), projections);
  for (size_t i = 0; i < upsamples_.size(); ++i) {
    h = torch::cat({Float32(h), skips.back()}, 1);
    skips.pop_back();
    h = Residual(up_[2 * i], h, projections);
    h = Residual(up_[2 * i + 1], h, projections);
    h = UpsampleByPhases(h, upsamples_[i]->weight, upsamples_[i]->bias);
  }
  h = ConvBlock(final_block_, Float32(h));
  return Float32(torch::conv1d(h, final_weight_, final_bias_)).permute({0, 2, 1});
}

}  // namespace stitchlab::planner
