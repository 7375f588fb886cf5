#include "worker/planner/fast/dense.h"

#include <oneapi/dnnl/dnnl.h>

#include <vector>

#include "worker/planner/fast/buffers.h"

namespace stitchlab::planner::fast {
namespace {

// Rows x [M, in] → [M, out]: the bias broadcast, then the product added onto it.
torch::Tensor LinearRows(const torch::Tensor& x, const torch::Tensor& weight,
                         const torch::Tensor& bias) {
  const int64_t rows = x.size(0), in = x.size(1), out = weight.size(0);
  torch::Tensor y = Empty({rows, out});
  y.copy_(bias.expand({rows, out}));
  Sgemm(false, true, rows, out, in, 1.0f, Data<float>(x), in, Data<float>(weight), in, 1.0f,
        Data<float>(y), out);
  return y;
}

class LinearFunction : public torch::autograd::Function<LinearFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x,
                               const torch::Tensor& weight, const torch::Tensor& bias) {
    ctx->save_for_backward({x, weight});
    return LinearRows(x, weight, bias);
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const torch::autograd::variable_list saved = ctx->get_saved_variables();
    const torch::Tensor &x = saved[0], &weight = saved[1];
    const torch::Tensor g = grads[0].to(torch::kFloat32).contiguous();
    const int64_t rows = x.size(0), in = x.size(1), out = weight.size(0);
    torch::Tensor x_grad, weight_grad, bias_grad;
    if (ctx->needs_input_grad(0)) {
      x_grad = Empty({rows, in});
      Sgemm(false, false, rows, in, out, 1.0f, Data<float>(g), out, Data<float>(weight), in, 0.0f,
            Data<float>(x_grad), in);
    }
    if (ctx->needs_input_grad(1)) {
      weight_grad = Empty({out, in});
      Sgemm(true, false, out, in, rows, 1.0f, Data<float>(g), out, Data<float>(x), in, 0.0f,
            Data<float>(weight_grad), in);
    }
    if (ctx->needs_input_grad(2)) bias_grad = g.sum(0);
    return {x_grad, weight_grad, bias_grad};
  }
};

}  // namespace

void Sgemm(bool transpose_a, bool transpose_b, int64_t m, int64_t n, int64_t k, float alpha,
           const float* a, int64_t lda, const float* b, int64_t ldb, float beta, float* c,
           int64_t ldc) {
  const dnnl_status_t status = dnnl_sgemm(transpose_a ? 'T' : 'N', transpose_b ? 'T' : 'N', m, n,
                                          k, alpha, a, lda, b, ldb, beta, c, ldc);
  TORCH_CHECK(status == dnnl_success, "oneDNN sgemm failed (status ", static_cast<int>(status),
              ") on ", m, "x", k, " · ", k, "x", n);
}

torch::Tensor Linear(const torch::Tensor& x, const torch::Tensor& weight,
                     const torch::Tensor& bias) {
  if (Bf16Compute()) return torch::linear(x, weight, bias);
  std::vector<int64_t> sizes = x.sizes().vec();
  sizes.back() = weight.size(0);
  const torch::Tensor rows = x.to(torch::kFloat32).contiguous().view({-1, x.size(-1)});
  const torch::Tensor w = weight.contiguous();
  const torch::Tensor y = torch::GradMode::is_enabled() ? LinearFunction::apply(rows, w, bias)
                                                        : LinearRows(rows, w, bias);
  return y.view(sizes);
}

}  // namespace stitchlab::planner::fast
