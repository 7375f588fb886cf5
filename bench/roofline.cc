#include "bench/roofline.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <functional>
#include <oneapi/dnnl/dnnl.hpp>

#include "absl/strings/str_cat.h"
#include "worker/planner/torch.h"

namespace stitchlab::bench {
namespace {

using dnnl::memory;
using planner::CountedOp;

// Seconds per call: the median of three batches of calls, each at least 20 ms, after a warm-up.
double SecondsPerCall(const std::function<void()>& call) {
  call();
  int per_batch = 1;
  std::vector<double> times;
  while (times.size() < 3) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < per_batch; ++i) call();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (seconds < 0.02 && times.empty()) {
      per_batch *= 2;
      continue;
    }
    times.push_back(seconds / per_batch);
  }
  std::sort(times.begin(), times.end());
  return times[1];
}

const dnnl::engine& Engine() {
  static const dnnl::engine engine(dnnl::engine::kind::cpu, 0);
  return engine;
}

// A memory of `desc`, filled with a small normal number (no denormals, no NaNs).
memory Filled(const memory::desc& desc) {
  memory m(desc, Engine());
  std::memset(m.get_data_handle(), 0x3c, desc.get_size());
  return m;
}

// The input length a "valid" convolution needs for the op's output length.
int64_t ValidInputLength(const CountedOp& op) {
  return (op.out_length - 1) * op.stride + op.kernel;
}

// oneDNN's primitives of one kind of convolution: direct, or transposed (deconvolution).
struct DirectConvolution {
  using Forward = dnnl::convolution_forward;
  using BackwardData = dnnl::convolution_backward_data;
  using BackwardWeights = dnnl::convolution_backward_weights;
  static constexpr dnnl::algorithm kAlgorithm = dnnl::algorithm::convolution_direct;
};
struct TransposedConvolution {
  using Forward = dnnl::deconvolution_forward;
  using BackwardData = dnnl::deconvolution_backward_data;
  using BackwardWeights = dnnl::deconvolution_backward_weights;
  static constexpr dnnl::algorithm kAlgorithm = dnnl::algorithm::deconvolution_direct;
};

// oneDNN's primitives of kind P on layouts of its choice (format any): forward, or the backward
// passes the op computed, on an input of `in_length` with zero padding (pad_left, pad_right).
// Ungrouped ops only.
template <typename P>
double OneDnnConvSeconds(const CountedOp& op, bool bf16, int64_t in_length, int64_t pad_left,
                         int64_t pad_right) {
  const auto low = bf16 ? memory::data_type::bf16 : memory::data_type::f32;
  const auto f32 = memory::data_type::f32;
  const auto any = memory::format_tag::any;
  const memory::dims src_dims = {op.batch, op.in, in_length};
  const memory::dims dst_dims = {op.batch, op.out, op.out_length};
  const memory::dims wei_dims = {op.out, op.in, op.kernel};
  const memory::dims strides = {op.stride}, left = {pad_left}, right = {pad_right};
  const auto algorithm = P::kAlgorithm;
  const memory::desc src(src_dims, low, any), wei(wei_dims, low, any), dst(dst_dims, f32, any);
  const memory::desc bias({op.out}, f32, memory::format_tag::x);
  auto forward_pd = typename P::Forward::primitive_desc(
      {dnnl::prop_kind::forward_training, algorithm, src, wei, bias, dst, strides, left, right},
      Engine());
  dnnl::stream stream(Engine());
  if (op.kind == CountedOp::Kind::kConv) {
    typename P::Forward primitive(forward_pd);
    memory s = Filled(forward_pd.src_desc()), w = Filled(forward_pd.weights_desc()),
           b = Filled(bias), d = Filled(forward_pd.dst_desc());
    return SecondsPerCall([&] {
      primitive.execute(
          stream,
          {{DNNL_ARG_SRC, s}, {DNNL_ARG_WEIGHTS, w}, {DNNL_ARG_BIAS, b}, {DNNL_ARG_DST, d}});
    });
  }
  double seconds = 0;
  const memory::desc diff_dst(dst_dims, low, any), diff_src(src_dims, f32, any),
      diff_wei(wei_dims, f32, any);
  if (op.grad_input) {
    auto pd = typename P::BackwardData::primitive_desc(
        {algorithm, diff_src, wei, diff_dst, strides, left, right}, Engine(), forward_pd);
    typename P::BackwardData primitive(pd);
    memory dd = Filled(pd.diff_dst_desc()), w = Filled(pd.weights_desc()),
           ds = Filled(pd.diff_src_desc());
    seconds += SecondsPerCall([&] {
      primitive.execute(stream,
                        {{DNNL_ARG_DIFF_DST, dd}, {DNNL_ARG_WEIGHTS, w}, {DNNL_ARG_DIFF_SRC, ds}});
    });
  }
  if (op.grad_weight) {
    auto pd = typename P::BackwardWeights::primitive_desc(
        {algorithm, src, diff_wei, bias, diff_dst, strides, left, right}, Engine(), forward_pd);
    typename P::BackwardWeights primitive(pd);
    memory s = Filled(pd.src_desc()), dd = Filled(pd.diff_dst_desc()),
           dw = Filled(pd.diff_weights_desc()), db = Filled(bias);
    seconds += SecondsPerCall([&] {
      primitive.execute(stream, {{DNNL_ARG_SRC, s},
                                 {DNNL_ARG_DIFF_DST, dd},
                                 {DNNL_ARG_DIFF_WEIGHTS, dw},
                                 {DNNL_ARG_DIFF_BIAS, db}});
    });
  }
  return seconds;
}

// A transposed op's zero padding as torch gives it: `padding` on both sides of the full output,
// less the output padding on the right.
struct TransposedPadding {
  int64_t pad = 0, output_padding = 0;
};
TransposedPadding PaddingOf(const CountedOp& op) {
  const int64_t full = (op.in_length - 1) * op.stride + op.kernel;
  TransposedPadding p;
  p.pad = (full - op.out_length + 1) / 2;
  p.output_padding = op.out_length - (full - 2 * p.pad);
  return p;
}

// LibTorch's convolution (oneDNN inside, on its NCW tensors), any op.
double TorchConvSeconds(const CountedOp& op, bool bf16) {
  const auto options = torch::TensorOptions().dtype(bf16 ? torch::kBFloat16 : torch::kFloat32);
  int64_t pad = 0, output_padding = 0, in_length = ValidInputLength(op);
  torch::Tensor weight;
  if (op.transposed) {
    in_length = op.in_length;
    const TransposedPadding p = PaddingOf(op);
    pad = p.pad;
    output_padding = p.output_padding;
    weight = torch::full({op.in, op.out / op.groups, op.kernel}, 0.01, options);
  } else {
    weight = torch::full({op.out, op.in / op.groups, op.kernel}, 0.01, options);
  }
  const torch::Tensor input = torch::full({op.batch, op.in, in_length}, 0.01, options);
  const torch::Tensor bias = torch::full({op.out}, 0.01, options);
  torch::NoGradGuard no_grad;
  const auto conv = [&] {
    return at::convolution(input, weight, bias, {op.stride}, {pad}, {1}, op.transposed,
                           {output_padding}, op.groups);
  };
  if (op.kind == CountedOp::Kind::kConv) return SecondsPerCall([&] { conv(); });
  const torch::Tensor grad_output = torch::full_like(conv(), 0.01);
  return SecondsPerCall([&] {
    at::convolution_backward(grad_output, input, weight, std::vector<int64_t>{op.out}, {op.stride},
                             {pad}, {1}, op.transposed, {output_padding}, op.groups,
                             {op.grad_input, op.grad_weight, false});
  });
}

double TorchMatmulSeconds(const CountedOp& op, bool bf16) {
  const auto options = torch::TensorOptions().dtype(bf16 ? torch::kBFloat16 : torch::kFloat32);
  const torch::Tensor a = torch::full({op.batch, op.m, op.k}, 0.01, options);
  const torch::Tensor b = torch::full({op.batch, op.k, op.n}, 0.01, options);
  torch::NoGradGuard no_grad;
  if (op.batch == 1) {
    const torch::Tensor a2 = a[0], b2 = b[0];
    return SecondsPerCall([&] { at::mm(a2, b2); });
  }
  return SecondsPerCall([&] { at::bmm(a, b); });
}

// oneDNN's matmul primitive (its GEMM, with layouts of its choice for the weights).
double OneDnnMatmulSeconds(const CountedOp& op, bool bf16) {
  const auto low = bf16 ? memory::data_type::bf16 : memory::data_type::f32;
  const memory::desc a({op.batch, op.m, op.k}, low, memory::format_tag::abc);
  const memory::desc b({op.batch, op.k, op.n}, low, memory::format_tag::any);
  const memory::desc c({op.batch, op.m, op.n}, memory::data_type::f32, memory::format_tag::abc);
  const auto pd = dnnl::matmul::primitive_desc({a, b, c}, Engine());
  dnnl::matmul primitive(pd);
  dnnl::stream stream(Engine());
  memory ma = Filled(pd.src_desc()), mb = Filled(pd.weights_desc()), mc = Filled(pd.dst_desc());
  return SecondsPerCall([&] {
    primitive.execute(stream, {{DNNL_ARG_SRC, ma}, {DNNL_ARG_WEIGHTS, mb}, {DNNL_ARG_DST, mc}});
  });
}

// oneDNN's sgemm, float32 only.
double OneDnnSgemmSeconds(const CountedOp& op) {
  std::vector<float> a(op.m * op.k, 0.01f), b(op.k * op.n, 0.01f), c(op.m * op.n);
  return op.batch * SecondsPerCall([&] {
           dnnl_sgemm('N', 'N', op.m, op.n, op.k, 1.0f, a.data(), op.k, b.data(), op.n, 0.0f,
                      c.data(), op.n);
         });
}

std::string Key(const CountedOp& op, bool bf16) {
  return absl::StrCat(static_cast<int>(op.kind), ":", op.batch, ",", op.in, ",", op.out, ",",
                      op.kernel, ",", op.in_length, ",", op.out_length, ",", op.stride, ",",
                      op.groups, ",", op.transposed, op.grad_input, op.grad_weight, ",", op.m, ",",
                      op.k, ",", op.n, bf16 ? ":bf16:" : ":f32:", torch::get_num_threads());
}

}  // namespace

KernelRate Roofline::Rate(const CountedOp& op, bool bf16) {
  const std::string key = Key(op, bf16);
  if (auto it = rates_.find(key); it != rates_.end()) return it->second;
  std::vector<std::pair<std::string, double>> candidates;  // kernel, seconds
  if (op.kind == CountedOp::Kind::kMatmul) {
    candidates.emplace_back(bf16 ? "torch-bf16-mm" : "openblas-sgemm",
                            TorchMatmulSeconds(op, bf16));
    candidates.emplace_back("onednn-matmul", OneDnnMatmulSeconds(op, bf16));
    if (!bf16) candidates.emplace_back("onednn-sgemm", OneDnnSgemmSeconds(op));
  } else {
    candidates.emplace_back("torch-conv", TorchConvSeconds(op, bf16));
    try {
      if (op.groups == 1 && !op.transposed) {
        candidates.emplace_back("onednn-conv", OneDnnConvSeconds<DirectConvolution>(
                                                   op, bf16, ValidInputLength(op), 0, 0));
      } else if (op.groups == 1) {
        const TransposedPadding p = PaddingOf(op);
        candidates.emplace_back(
            "onednn-deconv", OneDnnConvSeconds<TransposedConvolution>(op, bf16, op.in_length, p.pad,
                                                                      p.pad - p.output_padding));
      }
    } catch (const dnnl::error&) {
      // No such primitive on this CPU (e.g. bfloat16 without AVX-512): LibTorch's alone.
    }
  }
  const auto best =
      std::min_element(candidates.begin(), candidates.end(),
                       [](const auto& a, const auto& b) { return a.second < b.second; });
  KernelRate rate{op.flops / best->second / 1e9, best->first};
  rates_[key] = rate;
  return rate;
}

double Roofline::ModelRate(const std::vector<CountedOp>& ops, bool bf16) {
  double flops = 0, seconds = 0;
  for (const CountedOp& op : ops) {
    if (op.flops <= 0) continue;
    flops += op.flops;
    seconds += op.flops / (Rate(op, bf16).gflops * 1e9);
  }
  return seconds > 0 ? flops / seconds / 1e9 : 0;
}

}  // namespace stitchlab::bench
