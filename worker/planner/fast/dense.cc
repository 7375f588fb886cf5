#include "worker/planner/fast/dense.h"

#include <ATen/Parallel.h>
#include <oneapi/dnnl/dnnl.h>

#include <map>
#include <oneapi/dnnl/dnnl.hpp>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "worker/planner/fast/buffers.h"
#include "worker/planner/precision.h"

namespace stitchlab::planner::fast {
namespace {

// A row-major operand of a product: its rows × cols as the product reads them, stored
// transposed when the flag is set, with leading dimension ld.
struct Operand {
  const void* data;
  int64_t rows, cols, ld;
  bool transposed;
  dnnl::memory::desc Desc(dnnl::memory::data_type type) const {
    return dnnl::memory::desc({rows, cols}, type,
                              transposed ? dnnl::memory::dims{1, ld} : dnnl::memory::dims{ld, 1});
  }
};

// C [m, n] f32 (row-major, contiguous) = A · B (+ bias [n]) with bfloat16 A and B, accumulated
// in float32: oneDNN's matmul on plain strided layouts, which runs as fast at these shapes as
// its own blocked ones (docs/fast-path.md). The primitives are made once per shape, thread
// and torch thread count (oneDNN partitions a primitive's work for the thread count it is made
// under).
void Bf16Product(const Operand& a, const Operand& b, const float* bias, float* c) {
  using dnnl::memory;
  using Key = std::tuple<int64_t, int64_t, int64_t, int64_t, int64_t, bool, bool, bool, int>;
  struct Cached {
    dnnl::matmul::primitive_desc pd;
    dnnl::matmul primitive;
  };
  static const dnnl::engine engine(dnnl::engine::kind::cpu, 0);
  thread_local dnnl::stream stream(engine);
  thread_local std::map<Key, Cached> cache;
  const Key key = std::make_tuple(a.rows, a.cols, b.cols, a.ld, b.ld, a.transposed, b.transposed,
                                  bias != nullptr, at::get_num_threads());
  auto it = cache.find(key);
  if (it == cache.end()) {
    const memory::desc dst({a.rows, b.cols}, memory::data_type::f32, memory::format_tag::ab);
    const memory::desc a_desc = a.Desc(memory::data_type::bf16);
    const memory::desc b_desc = b.Desc(memory::data_type::bf16);
    dnnl::matmul::primitive_desc pd =
        bias == nullptr
            ? dnnl::matmul::primitive_desc({a_desc, b_desc, dst}, engine)
            : dnnl::matmul::primitive_desc(
                  {a_desc, b_desc,
                   memory::desc({1, b.cols}, memory::data_type::f32, memory::format_tag::ab), dst},
                  engine);
    dnnl::matmul primitive(pd);
    it = cache.emplace(key, Cached{pd, primitive}).first;
  }
  const Cached& m = it->second;
  memory a_mem(m.pd.src_desc(), engine, const_cast<void*>(a.data));
  memory b_mem(m.pd.weights_desc(), engine, const_cast<void*>(b.data));
  memory c_mem(m.pd.dst_desc(), engine, c);
  std::unordered_map<int, memory> args{
      {DNNL_ARG_SRC, a_mem}, {DNNL_ARG_WEIGHTS, b_mem}, {DNNL_ARG_DST, c_mem}};
  if (bias != nullptr) {
    args.emplace(DNNL_ARG_BIAS, memory(m.pd.bias_desc(), engine, const_cast<float*>(bias)));
  }
  m.primitive.execute(stream, args);
  stream.wait();
}

torch::Tensor Bf16(const torch::Tensor& t) { return t.to(torch::kBFloat16).contiguous(); }

// Rows x [M, in] bfloat16 · weight [out, in] bfloat16 + bias → [M, out] float32.
torch::Tensor Bf16LinearRows(const torch::Tensor& x, const torch::Tensor& weight,
                             const torch::Tensor& bias) {
  const int64_t rows = x.size(0), in = x.size(1), out = weight.size(0);
  torch::Tensor y = Empty({rows, out});
  const torch::Tensor b = bias.to(torch::kFloat32).contiguous();
  Bf16Product({x.data_ptr(), rows, in, in, false}, {weight.data_ptr(), in, out, in, true},
              Data<float>(b), Data<float>(y));
  return y;
}

// The linear layer under BF16 compute: x and the weight in bfloat16 (kept for the backward),
// every product bfloat16 with float32 accumulation and output, the gradients float32.
class Bf16LinearFunction : public torch::autograd::Function<Bf16LinearFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x,
                               const torch::Tensor& weight, const torch::Tensor& bias) {
    const torch::Tensor xb = Bf16(x), wb = Bf16(weight);
    ctx->save_for_backward({xb, wb});
    return Bf16LinearRows(xb, wb, bias);
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const torch::autograd::variable_list saved = ctx->get_saved_variables();
    const torch::Tensor &xb = saved[0], &wb = saved[1];
    const torch::Tensor g = grads[0].to(torch::kFloat32).contiguous();
    const torch::Tensor gb = Bf16(g);
    const int64_t rows = xb.size(0), in = xb.size(1), out = wb.size(0);
    torch::Tensor x_grad, weight_grad, bias_grad;
    if (ctx->needs_input_grad(0)) {
      x_grad = Empty({rows, in});
      Bf16Product({gb.data_ptr(), rows, out, out, false}, {wb.data_ptr(), out, in, in, false},
                  nullptr, Data<float>(x_grad));
    }
    if (ctx->needs_input_grad(1)) {
      weight_grad = Empty({out, in});
      Bf16Product({gb.data_ptr(), out, rows, out, true}, {xb.data_ptr(), rows, in, in, false},
                  nullptr, Data<float>(weight_grad));
    }
    if (ctx->needs_input_grad(2)) bias_grad = g.sum(0);
    return {x_grad, weight_grad, bias_grad};
  }
};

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
  const dnnl_status_t status = dnnl_sgemm(transpose_a ? 'T' : 'N', transpose_b ? 'T' : 'N', m, n, k,
                                          alpha, a, lda, b, ldb, beta, c, ldc);
  TORCH_CHECK(status == dnnl_success, "oneDNN sgemm failed (status ", static_cast<int>(status),
              ") on ", m, "x", k, " · ", k, "x", n);
}

torch::Tensor Linear(const torch::Tensor& x, const torch::Tensor& weight,
                     const torch::Tensor& bias) {
  std::vector<int64_t> sizes = x.sizes().vec();
  sizes.back() = weight.size(0);
  const bool grad = torch::GradMode::is_enabled();
  torch::Tensor y;
  if (Bf16Compute()) {
    const torch::Tensor rows = x.contiguous().view({-1, x.size(-1)});
    y = grad ? Bf16LinearFunction::apply(rows, weight, bias)
             : Bf16LinearRows(Bf16(rows), Bf16(weight), bias);
  } else {
    const torch::Tensor rows = x.to(torch::kFloat32).contiguous().view({-1, x.size(-1)});
    const torch::Tensor w = weight.contiguous();
    y = grad ? LinearFunction::apply(rows, w, bias) : LinearRows(rows, w, bias);
  }
  return y.view(sizes);
}

}  // namespace stitchlab::planner::fast
