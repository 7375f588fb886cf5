#include "worker/planner/fast/fast_dit.h"

#include <vector>

#include "worker/planner/fast/attention.h"
#include "worker/planner/fast/buffers.h"
#include "worker/planner/fast/dense.h"
#include "worker/planner/fast/fused_ops.h"
#include "worker/planner/models/layers.h"
#include "worker/planner/models/time_embedding.h"

namespace stitchlab::planner {
namespace {

using fast::Data;

torch::Tensor Linear(const torch::Tensor& x, const torch::nn::Linear& layer) {
  return fast::Linear(x, layer->weight, layer->bias);
}

class GeluFunction : public torch::autograd::Function<GeluFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x) {
    ctx->save_for_backward({x});
    torch::Tensor out = torch::empty_like(x);
    fast::GeluTanhForward(Data<float>(x), Data<float>(out), x.numel());
    return out;
  }
  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const torch::Tensor x = ctx->get_saved_variables()[0];
    const torch::Tensor grad = grads[0].to(torch::kFloat32).contiguous();
    torch::Tensor grad_x = torch::empty_like(x);
    fast::GeluTanhBackward(Data<float>(grad), Data<float>(x), Data<float>(grad_x), x.numel());
    return {grad_x};
  }
};

// torch::gelu(x, "tanh") in one vectorised pass each way, on the float32 that fast::Linear
// returns (also under BF16 compute).
torch::Tensor Gelu(const torch::Tensor& x) {
  TORCH_CHECK(x.scalar_type() == torch::kFloat32, "GELU: the fast kernels read float32");
  const torch::Tensor input = x.contiguous();
  if (torch::GradMode::is_enabled()) return GeluFunction::apply(input);
  torch::Tensor out = torch::empty_like(input);
  fast::GeluTanhForward(Data<float>(input), Data<float>(out), input.numel());
  return out;
}

// LN(x) (non-affine, eps 1e-6) · (1 + scale [batch, d]) + shift [batch, d], x [batch, L, d].
torch::Tensor NormalizeModulate(const torch::Tensor& x, const torch::Tensor& shift,
                                const torch::Tensor& scale) {
  const torch::Tensor normal = torch::layer_norm(x, {x.size(-1)}, {}, {}, 1e-6);
  return torch::addcmul(shift.unsqueeze(1), normal, 1 + scale.unsqueeze(1));
}

}  // namespace

FastDiTImpl::FastDiTImpl(const DiTOptions& options, int64_t state_dim, int64_t horizon)
    : DiTImpl(options, state_dim, horizon) {}

torch::Tensor FastDiTImpl::forward(const torch::Tensor& x, const torch::Tensor& t) {
  torch::Tensor c =
      SinusoidalEmbedding(t, options_.time_embedding_dim, options_.integer_time_embedding);
  c = Mish(Linear(Mish(Linear(c, time_first_)), time_second_));
  torch::Tensor h = Linear(StateFourierFeatures(x, options_.fourier_features), x_proj_) +
                    PositionFor(x);  // [batch, horizon, d].
  for (const DiTBlock& block : blocks_) h = Block(*block, h, c);
  const std::vector<torch::Tensor> m = Linear(torch::silu(c), final_modulation_).chunk(2, 1);
  return Float32(Linear(NormalizeModulate(h, m[0], m[1]), head_));
}

torch::Tensor FastDiTImpl::Block(const DiTBlockImpl& block, const torch::Tensor& x,
                                 const torch::Tensor& c) const {
  const std::vector<torch::Tensor> m = Linear(torch::silu(c), block.modulation_).chunk(6, 1);
  torch::Tensor h = NormalizeModulate(x, m[0], m[1]);
  const torch::Tensor out = torch::addcmul(x, m[2].unsqueeze(1), Attend(block, h));
  h = NormalizeModulate(out, m[3], m[4]);
  h = Linear(Gelu(Linear(h, block.mlp_in_)), block.mlp_out_);
  return torch::addcmul(out, m[5].unsqueeze(1), h);
}

torch::Tensor FastDiTImpl::Attend(const DiTBlockImpl& block, const torch::Tensor& h) const {
  const torch::nn::MultiheadAttention& attention = block.attention_;
  const torch::Tensor qkv = fast::Linear(h, attention->in_proj_weight, attention->in_proj_bias);
  return Linear(fast::SelfAttention(qkv, block.heads_), attention->out_proj);
}

}  // namespace stitchlab::planner
