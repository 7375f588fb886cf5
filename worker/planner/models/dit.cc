#include "worker/planner/models/dit.h"

#include <cmath>
#include <string>

#include "worker/planner/models/layers.h"
#include "worker/planner/models/time_embedding.h"

namespace stitchlab::planner {
namespace {

namespace nn = torch::nn;

// x [batch, horizon, d] · (1 + scale [batch, d]) + shift [batch, d].
torch::Tensor Modulate(const torch::Tensor& x, const torch::Tensor& shift,
                       const torch::Tensor& scale) {
  return x * (1 + scale.unsqueeze(1)) + shift.unsqueeze(1);
}

torch::Tensor Normalize(const torch::Tensor& x, int64_t d) {
  return torch::layer_norm(x, {d}, /*weight=*/{}, /*bias=*/{}, /*eps=*/1e-6);
}

void XavierInit(const nn::Linear& linear) {
  nn::init::xavier_uniform_(linear->weight);
  nn::init::zeros_(linear->bias);
}

void ZeroInit(const nn::Linear& linear) {
  nn::init::zeros_(linear->weight);
  nn::init::zeros_(linear->bias);
}

// Positions [horizon, d]: CleanDiffuser's SinusoidalEmbedding(d) of 0..horizon − 1.
torch::Tensor PositionEmbedding(int64_t horizon, int64_t d) {
  return SinusoidalEmbedding(torch::arange(horizon, torch::kFloat32), d, false);
}

}  // namespace

DiTBlockImpl::DiTBlockImpl(int64_t d_model, int64_t heads) : d_model_(d_model), heads_(heads) {
  attention_ = register_module(
      "attention", nn::MultiheadAttention(nn::MultiheadAttentionOptions(d_model, heads)));
  mlp_in_ = register_module("mlp_in", nn::Linear(d_model, 4 * d_model));
  mlp_out_ = register_module("mlp_out", nn::Linear(4 * d_model, d_model));
  modulation_ = register_module("modulation", nn::Linear(d_model, 6 * d_model));
  XavierInit(attention_->out_proj);  // in_proj is already Xavier-uniform, biases zero.
  XavierInit(mlp_in_);
  XavierInit(mlp_out_);
  ZeroInit(modulation_);
}

torch::Tensor DiTBlockImpl::forward(const torch::Tensor& x, const torch::Tensor& c) {
  const std::vector<torch::Tensor> m = modulation_(torch::silu(c)).chunk(6, 1);
  torch::Tensor h = Modulate(Normalize(x, d_model_), m[0], m[1]);
  torch::Tensor out = x + m[2].unsqueeze(1) * Attend(h);
  h = Modulate(Normalize(out, d_model_), m[3], m[4]);
  h = mlp_out_(torch::gelu(mlp_in_(h), "tanh"));
  return out + m[5].unsqueeze(1) * h;
}

torch::Tensor DiTBlockImpl::Attend(const torch::Tensor& h) {
  // Multi-head self-attention with the MultiheadAttention module's parameters, in the
  // batch-first layout: the module's own forward wants [horizon, batch, d] and reshapes through
  // strided views, measured slower.
  const int64_t batch = h.size(0), horizon = h.size(1), head_dim = d_model_ / heads_;
  torch::Tensor qkv = torch::linear(h, attention_->in_proj_weight, attention_->in_proj_bias)
                          .view({batch, horizon, 3, heads_, head_dim})
                          .permute({2, 0, 3, 1, 4});  // [3, batch, heads, horizon, head_dim]
  torch::Tensor scores =
      torch::matmul(qkv[0], qkv[1].transpose(-2, -1)) / std::sqrt(static_cast<double>(head_dim));
  torch::Tensor attended = torch::matmul(torch::softmax(scores, -1), qkv[2])
                               .transpose(1, 2)
                               .reshape({batch, horizon, d_model_});
  return attention_->out_proj(attended);
}

DiTImpl::DiTImpl(const DiTOptions& options, int64_t state_dim, int64_t horizon)
    : options_(options) {
  const int64_t d = options.d_model;
  x_proj_ =
      register_module("x_proj", nn::Linear(state_dim * (1 + 2 * options.fourier_features), d));
  time_first_ = register_module("time_first", nn::Linear(options.time_embedding_dim, d));
  time_second_ = register_module("time_second", nn::Linear(d, d));
  for (int64_t i = 0; i < options.depth; ++i) {
    blocks_.push_back(register_module("block" + std::to_string(i), DiTBlock(d, options.heads)));
  }
  final_modulation_ = register_module("final_modulation", nn::Linear(d, 2 * d));
  head_ = register_module("head", nn::Linear(d, state_dim));
  position_ = register_buffer("position", PositionEmbedding(horizon, d));
  XavierInit(x_proj_);
  for (const nn::Linear& linear : {time_first_, time_second_}) {
    nn::init::normal_(linear->weight, 0.0, 0.02);
    nn::init::zeros_(linear->bias);
  }
  ZeroInit(final_modulation_);
  ZeroInit(head_);
}

torch::Tensor DiTImpl::PositionFor(const torch::Tensor& x) const {
  if (x.size(1) == position_.size(0)) return position_;
  return PositionEmbedding(x.size(1), options_.d_model).to(x.device());
}

torch::Tensor DiTImpl::forward(const torch::Tensor& x, const torch::Tensor& t) {
  const int64_t d = options_.d_model;
  torch::Tensor c =
      SinusoidalEmbedding(t, options_.time_embedding_dim, options_.integer_time_embedding);
  c = Mish(time_second_(Mish(time_first_(c))));
  torch::Tensor h = x_proj_(StateFourierFeatures(x, options_.fourier_features)) +
                    PositionFor(x);  // [batch, horizon, d].
  for (DiTBlock& block : blocks_) h = block(h, c);
  const std::vector<torch::Tensor> m = final_modulation_(torch::silu(c)).chunk(2, 1);
  return Float32(head_(Modulate(Normalize(h, d), m[0], m[1])));
}

}  // namespace stitchlab::planner
