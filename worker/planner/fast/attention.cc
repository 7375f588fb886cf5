#include "worker/planner/fast/attention.h"

#include <ATen/Parallel.h>

#include <cmath>
#include <vector>

#include "worker/planner/fast/buffers.h"
#include "worker/planner/fast/dense.h"
#include "worker/planner/fast/fused_ops.h"

namespace stitchlab::planner::fast {
namespace {

// Where head h of sample b lies in qkv [B, L, 3d] (row stride 3d) and in [B, L, d] (stride d).
struct Heads {
  int64_t batch, length, d, heads, head_dim;
  float scale;  // 1/√head_dim

  Heads(const torch::Tensor& qkv, int64_t heads)
      : batch(qkv.size(0)),
        length(qkv.size(1)),
        d(qkv.size(2) / 3),
        heads(heads),
        head_dim(d / heads),
        scale(static_cast<float>(1.0 / std::sqrt(static_cast<double>(d / heads)))) {}
  int64_t pairs() const { return batch * heads; }
  int64_t scores() const { return length * length; }
  // Offsets of pair i's query (+ d: key, + 2d: value) and of its output columns.
  int64_t query(int64_t i) const { return (i / heads) * length * 3 * d + (i % heads) * head_dim; }
  int64_t output(int64_t i) const { return (i / heads) * length * d + (i % heads) * head_dim; }
};

// out [B, L, d] = attention of qkv; each pair's softmax into `probabilities` [pairs, L, L] when
// it is not null (for the backward), else into per-task scratch.
void Forward(const Heads& g, const float* qkv, float* probabilities, float* out) {
  const int64_t l = g.length, hd = g.head_dim, ld_qkv = 3 * g.d;
  at::parallel_for(0, g.pairs(), 1, [&](int64_t begin, int64_t end) {
    std::vector<float> scratch(probabilities == nullptr ? g.scores() : 0);
    for (int64_t i = begin; i < end; ++i) {
      const float* q = qkv + g.query(i);
      float* p = probabilities == nullptr ? scratch.data() : probabilities + i * g.scores();
      Sgemm(false, true, l, l, hd, g.scale, q, ld_qkv, q + g.d, ld_qkv, 0.0f, p, l);
      SoftmaxRows(p, l, l);
      Sgemm(false, false, l, hd, l, 1.0f, p, l, q + 2 * g.d, ld_qkv, 0.0f, out + g.output(i), g.d);
    }
  });
}

// dL/dqkv [B, L, 3d] from dL/dout [B, L, d] and the forward's softmax.
void Backward(const Heads& g, const float* qkv, const float* probabilities, const float* grad,
              float* grad_qkv) {
  const int64_t l = g.length, hd = g.head_dim, ld_qkv = 3 * g.d;
  at::parallel_for(0, g.pairs(), 1, [&](int64_t begin, int64_t end) {
    std::vector<float> ds(g.scores());
    for (int64_t i = begin; i < end; ++i) {
      const float* q = qkv + g.query(i);
      const float* p = probabilities + i * g.scores();
      const float* go = grad + g.output(i);
      float* gq = grad_qkv + g.query(i);
      Sgemm(true, false, l, hd, l, 1.0f, p, l, go, g.d, 0.0f, gq + 2 * g.d, ld_qkv);  // dv = pᵀ·do
      Sgemm(false, true, l, l, hd, 1.0f, go, g.d, q + 2 * g.d, ld_qkv, 0.0f, ds.data(), l);  // dp
      SoftmaxBackwardRows(p, ds.data(), l, l);  // → ds
      Sgemm(false, false, l, hd, l, g.scale, ds.data(), l, q + g.d, ld_qkv, 0.0f, gq, ld_qkv);
      Sgemm(true, false, l, hd, l, g.scale, ds.data(), l, q, ld_qkv, 0.0f, gq + g.d, ld_qkv);
    }
  });
}

class AttentionFunction : public torch::autograd::Function<AttentionFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& qkv,
                               int64_t heads) {
    const Heads g(qkv, heads);
    torch::Tensor probabilities = Empty({g.pairs(), g.length, g.length});
    torch::Tensor out = Empty({g.batch, g.length, g.d});
    Forward(g, Data<float>(qkv), Data<float>(probabilities), Data<float>(out));
    ctx->save_for_backward({qkv, probabilities});
    ctx->saved_data["heads"] = heads;
    return out;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const torch::autograd::variable_list saved = ctx->get_saved_variables();
    const torch::Tensor &qkv = saved[0], &probabilities = saved[1];
    const Heads g(qkv, ctx->saved_data["heads"].toInt());
    const torch::Tensor grad = grads[0].to(torch::kFloat32).contiguous();
    torch::Tensor grad_qkv = torch::empty_like(qkv);
    Backward(g, Data<float>(qkv), Data<float>(probabilities), Data<float>(grad),
             Data<float>(grad_qkv));
    return {grad_qkv, torch::Tensor()};
  }
};

}  // namespace

torch::Tensor SelfAttention(const torch::Tensor& qkv, int64_t heads) {
  TORCH_CHECK(qkv.dim() == 3 && qkv.size(2) % (3 * heads) == 0,
              "attention: qkv must be [batch, L, 3·d] with d a multiple of ", heads, " heads");
  TORCH_CHECK(qkv.scalar_type() == torch::kFloat32, "attention: qkv must be float32");
  const torch::Tensor input = qkv.contiguous();
  if (torch::GradMode::is_enabled()) return AttentionFunction::apply(input, heads);
  const Heads g(input, heads);
  torch::Tensor out = Empty({g.batch, g.length, g.d});
  Forward(g, Data<float>(input), nullptr, Data<float>(out));
  return out;
}

}  // namespace stitchlab::planner::fast
