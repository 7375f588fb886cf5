#include "worker/planner/fast/unet_blocks.h"

#include <utility>

#include "worker/planner/fast/buffers.h"
#include "worker/planner/fast/fused_ops.h"
#include "worker/planner/models/layers.h"
#include "worker/planner/models/unet.h"

namespace stitchlab::planner::fast {
namespace {

constexpr float kGroupNormEps = 1e-5f;  // torch::nn::GroupNorm's default.

// A [B, C] term's data, or null for an absent one (numel 0).
const float* TermData(const torch::Tensor& term) {
  return term.numel() > 0 ? Data<float>(term) : nullptr;
}

// The forward on y [B, L, C]; mean and rstd are what the backward reads.
struct GroupNormMishResult {
  torch::Tensor out, mean, rstd;
};
GroupNormMishResult Forward(const torch::Tensor& y, const torch::Tensor& gain,
                            const torch::Tensor& beta, const torch::Tensor& scale,
                            const torch::Tensor& add, int64_t groups) {
  const int64_t b = y.size(0), l = y.size(1), c = y.size(2);
  GroupNormMishResult r{torch::empty_like(y), Empty({b * groups}), Empty({b * groups})};
  GroupNormMishForward(Data<float>(y), b, l, c, groups, Data<float>(gain), Data<float>(beta),
                       kGroupNormEps, TermData(scale), TermData(add), Data<float>(r.out),
                       Data<float>(r.mean), Data<float>(r.rstd));
  return r;
}

// GroupNorm → Mish (→ × scale) (→ + add) as one autograd node. An absent term is an empty
// tensor (numel 0): autograd's apply cannot take an undefined one.
class GroupNormMishFunction : public torch::autograd::Function<GroupNormMishFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& y,
                               const torch::Tensor& gain, const torch::Tensor& beta,
                               const torch::Tensor& scale, const torch::Tensor& add,
                               int64_t groups) {
    GroupNormMishResult r = Forward(y, gain, beta, scale, add, groups);
    ctx->save_for_backward({y, gain, beta, scale});
    ctx->saved_data["mean"] = r.mean;
    ctx->saved_data["rstd"] = r.rstd;
    ctx->saved_data["groups"] = groups;
    ctx->saved_data["has_add"] = add.numel() > 0;
    return r.out;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor &y = saved[0], &gain = saved[1], &beta = saved[2], &scale = saved[3];
    const torch::Tensor grad_out = Float32(grads[0]).contiguous();
    const int64_t b = y.size(0), l = y.size(1), c = y.size(2);
    const int64_t groups = ctx->saved_data["groups"].toInt();
    torch::Tensor grad_y = torch::empty_like(y), grad_gain = torch::empty_like(gain),
                  grad_beta = torch::empty_like(beta), grad_scale, grad_add;
    if (scale.numel() > 0) grad_scale = Empty({b, c});
    if (ctx->saved_data["has_add"].toBool()) grad_add = Empty({b, c});
    GroupNormMishBackward(Data<float>(grad_out), Data<float>(y), b, l, c, groups,
                          Data<float>(ctx->saved_data["mean"].toTensor()),
                          Data<float>(ctx->saved_data["rstd"].toTensor()), Data<float>(gain),
                          Data<float>(beta), TermData(scale), Data<float>(grad_y),
                          Data<float>(grad_gain), Data<float>(grad_beta),
                          grad_scale.defined() ? Data<float>(grad_scale) : nullptr,
                          grad_add.defined() ? Data<float>(grad_add) : nullptr);
    return {grad_y, grad_gain, grad_beta, grad_scale, grad_add, torch::Tensor()};
  }
};

}  // namespace

bool DerivedWeight::MadeFrom(const std::vector<torch::Tensor>& sources) const {
  if (sources.size() != key_.size()) return false;
  for (size_t i = 0; i < sources.size(); ++i) {
    if (key_[i] !=
        std::make_pair<const void*, uint32_t>(sources[i].data_ptr(), sources[i]._version())) {
      return false;
    }
  }
  return true;
}

torch::Tensor GroupNormMish(const torch::Tensor& y, const torch::Tensor& gain,
                            const torch::Tensor& beta, const torch::Tensor& scale,
                            const torch::Tensor& add, int64_t groups) {
  const torch::Tensor none = torch::empty({0});
  const torch::Tensor times = scale.defined() ? scale.contiguous() : none;
  const torch::Tensor plus = add.defined() ? add.contiguous() : none;
  if (torch::GradMode::is_enabled() &&
      (y.requires_grad() || gain.requires_grad() || beta.requires_grad() || times.requires_grad() ||
       plus.requires_grad())) {
    return GroupNormMishFunction::apply(y, gain, beta, times, plus, groups);
  }
  return Forward(y, gain, beta, times, plus, groups).out;
}

ConvBlock ConvBlock::Of(const torch::Tensor& weight, const torch::Tensor& bias,
                        const torch::Tensor& gain, const torch::Tensor& beta) {
  const int64_t k = weight.size(2);
  return ConvBlock{weight,
                   bias,
                   gain,
                   beta,
                   UNetGroups(weight.size(0)),
                   TimeMajorConv(ConvGeometry{k, 1, k / 2, k / 2})};
}

torch::Tensor Upsample::operator()(const torch::Tensor& x) {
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

torch::Tensor ResidualParts::Skip(const torch::Tensor& x) const {
  if (!residual_weight.defined()) return x;
  return Float32(torch::linear(x, residual_weight.squeeze(2), residual_bias));
}

ResidualParts TimeMajorLevels::Parts(NamedParameters& named, const std::string& projection,
                                     ConvBlock block1, ConvBlock block2) {
  int64_t offset = 0;
  for (const torch::Tensor& w : projection_weights_) offset += w.size(0);
  ResidualParts p{std::move(block1),
                  std::move(block2),
                  named[projection + ".weight"],
                  named[projection + ".bias"],
                  torch::Tensor(),
                  torch::Tensor(),
                  offset};
  if (named.contains("residual.weight")) {
    p.residual_weight = named["residual.weight"];
    p.residual_bias = named["residual.bias"];
  }
  projection_weights_.push_back(p.projection_weight);
  projection_biases_.push_back(p.projection_bias);
  return p;
}

void TimeMajorLevels::TakeResampling(const std::vector<torch::nn::Conv1d>& downsamples,
                                     const std::vector<torch::nn::ConvTranspose1d>& upsamples) {
  for (const torch::nn::Conv1d& conv : downsamples) {
    TORCH_CHECK(conv->weight.size(2) == 3, "the U-Net's downsampling has kernel 3");
    downsamples_.push_back(Downsample{conv->weight, conv->bias});
  }
  for (const torch::nn::ConvTranspose1d& conv : upsamples) {
    upsamples_.push_back(std::make_unique<Upsample>());
    upsamples_.back()->weight = conv->weight;
    upsamples_.back()->bias = conv->bias;
  }
}

torch::Tensor TimeMajorLevels::Final(const torch::Tensor& h) {
  return Float32(torch::linear((*final_block_)(h), final_weight_.squeeze(2), final_bias_));
}

torch::Tensor TimeMajorLevels::Projections(const torch::Tensor& input) {
  return Float32(torch::linear(
      input,
      joint_weight_.Get(projection_weights_, [&] { return torch::cat(projection_weights_); }),
      joint_bias_.Get(projection_biases_, [&] { return torch::cat(projection_biases_); })));
}

}  // namespace stitchlab::planner::fast
