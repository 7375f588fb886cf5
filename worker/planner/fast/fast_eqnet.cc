#include "worker/planner/fast/fast_eqnet.h"

#include <string>

#include "worker/planner/fast/buffers.h"
#include "worker/planner/fast/fused_ops.h"
#include "worker/planner/fast/onednn_conv.h"
#include "worker/planner/models/layers.h"
#include "worker/planner/precision.h"

namespace stitchlab::planner {

using fast::Addend;
using fast::Bf16;
using fast::Conv1dPrimitives;
using fast::ConvShape;
using fast::Data;
using fast::Empty;
using fast::PackedWeights;
using fast::Rows;

// The parameters of one block, in the order the block function takes and returns them.
enum Param { kW1, kB1, kW2, kB2, kGain1, kBeta1, kGain2, kBeta2 };  // final: kW1..kB2, scale, bias
constexpr int kScale = 4, kBias = 5;

struct FastEqNetImpl::BlockPlan {
  int64_t in = 0, out = 0, kernel = 0;
  bool final_block = false, skip = false;
  Padding padding = Padding::kReplicate;
  std::vector<torch::Tensor> params;  // the EqNetBlock's own tensors (shared, not copies).
  torch::Tensor emb_weight, emb_bias;
  PackedWeights packed1, packed2;
  int64_t pad() const { return (kernel - 1) / 2; }
};

namespace {

constexpr float kLayerNormEps = 1e-5f;  // ChannelLayerNorm's default.

using Plan = FastEqNetImpl::BlockPlan;

// What one forward call of a block fixes beyond its plan.
struct BlockCall {
  Plan* plan;
  int64_t batch, length, out_pad;  // out_pad: the next block's padding (0 after the last).
  bool bf16;
  const float* addend_after;  // [length, out] added after the block (the encoding), or null.
  bool for_backward;          // keep what the backward reads (Mish's slopes)
};

// Every buffer of one block's forward that its backward reads.
struct BlockBuffers {
  torch::Tensor conv1_input;  // x_pad, or its bfloat16 copy
  torch::Tensor y1, mean1, rstd1, slope1, a1, y2, mean2, rstd2, slope2, out;
};

ConvShape Shape(const BlockCall& call, int64_t in, int64_t out) {
  return ConvShape{call.batch, in, out, call.plan->kernel, call.length, call.bf16};
}

// x_pad [B, L + 2p, in] f32 contiguous with its edges written; e [B, out] f32.
BlockBuffers BlockForward(const BlockCall& call, const torch::Tensor& x_pad,
                          const torch::Tensor& e) {
  Plan& plan = *call.plan;
  const std::vector<torch::Tensor>& w = plan.params;
  const int64_t b = call.batch, l = call.length, p = plan.pad(), c = plan.out;
  const Rows in_rows{b, l, p, plan.in}, mid_rows{b, l, p, c}, out_rows{b, l, call.out_pad, c};
  BlockBuffers s;
  if (call.bf16) {
    s.conv1_input = Empty({b, l + 2 * p, plan.in}, true);
    fast::ToBf16(Data<float>(x_pad), Data<Bf16>(s.conv1_input), in_rows);
  } else {
    s.conv1_input = x_pad;
  }
  const Conv1dPrimitives& conv1 = Conv1dPrimitives::Get(Shape(call, plan.in, c));
  s.y1 = Empty({b, l, c});
  conv1.Forward(s.conv1_input.data_ptr(), w[kW1], w[kB1], plan.packed1, Data<float>(s.y1));
  const Addend emb{Data<float>(e), c, 0};
  s.a1 = Empty({b, l + 2 * p, c}, call.bf16);
  if (plan.final_block) {
    if (call.bf16) {
      fast::AddForward(Data<float>(s.y1), emb, Data<Bf16>(s.a1), mid_rows, plan.padding);
    } else {
      fast::AddForward(Data<float>(s.y1), emb, Data<float>(s.a1), mid_rows, plan.padding);
    }
  } else {
    s.mean1 = Empty({b * l});
    s.rstd1 = Empty({b * l});
    if (call.for_backward) s.slope1 = Empty({b, l, c});
    const float *gain = Data<float>(w[kGain1]), *beta = Data<float>(w[kBeta1]);
    float* slope = call.for_backward ? Data<float>(s.slope1) : nullptr;
    if (call.bf16) {
      fast::NormMishForward(Data<float>(s.y1), gain, beta, kLayerNormEps, emb, Data<float>(s.mean1),
                            Data<float>(s.rstd1), slope, Data<Bf16>(s.a1), mid_rows, plan.padding);
    } else {
      fast::NormMishForward(Data<float>(s.y1), gain, beta, kLayerNormEps, emb, Data<float>(s.mean1),
                            Data<float>(s.rstd1), slope, Data<float>(s.a1), mid_rows, plan.padding);
    }
  }
  const Conv1dPrimitives& conv2 = Conv1dPrimitives::Get(Shape(call, c, c));
  s.y2 = Empty({b, l, c});
  conv2.Forward(s.a1.data_ptr(), w[kW2], w[kB2], plan.packed2, Data<float>(s.y2));
  s.out = Empty({b, l + 2 * call.out_pad, c});
  if (plan.final_block) {
    fast::ScaleBiasForward(Data<float>(s.y2), w[kScale].item<float>(), w[kBias].item<float>(),
                           Data<float>(s.out), b * l * c);
    return s;
  }
  Addend after;
  if (plan.skip) {
    after = Addend{Data<float>(x_pad) + p * plan.in, (l + 2 * p) * plan.in, plan.in};
  } else if (call.addend_after) {
    after = Addend{call.addend_after, 0, c};
  }
  s.mean2 = Empty({b * l});
  s.rstd2 = Empty({b * l});
  if (call.for_backward) s.slope2 = Empty({b, l, c});
  fast::NormMishForward(Data<float>(s.y2), Data<float>(w[kGain2]), Data<float>(w[kBeta2]),
                        kLayerNormEps, after, Data<float>(s.mean2), Data<float>(s.rstd2),
                        call.for_backward ? Data<float>(s.slope2) : nullptr, Data<float>(s.out),
                        out_rows, plan.padding);
  return s;
}

// The gradients of one block: of x_pad (undefined unless wanted), e, and each parameter.
struct BlockGrads {
  torch::Tensor x_pad, e;
  std::vector<torch::Tensor> params;
};

template <typename T>
BlockGrads BlockBackwardAs(const BlockCall& call, const BlockBuffers& s,
                           const torch::Tensor& grad_out, bool want_x) {
  Plan& plan = *call.plan;
  const std::vector<torch::Tensor>& w = plan.params;
  const int64_t b = call.batch, l = call.length, p = plan.pad(), c = plan.out;
  const Rows in_rows{b, l, p, plan.in}, mid_rows{b, l, p, c}, out_rows{b, l, call.out_pad, c};
  const Conv1dPrimitives& conv1 = Conv1dPrimitives::Get(Shape(call, plan.in, c));
  const Conv1dPrimitives& conv2 = Conv1dPrimitives::Get(Shape(call, c, c));
  BlockGrads g;
  g.params.resize(w.size());
  for (size_t i = 0; i < w.size(); ++i) g.params[i] = torch::empty_like(w[i]);
  g.e = Empty({b, c});

  // Second half: grad of y2, then conv2's weights and input.
  torch::Tensor grad_y2 = Empty({b, l, c}, call.bf16);
  torch::Tensor folded_out;  // grad_out with its edges folded in (non-final blocks)
  if (plan.final_block) {
    double grad_scale = 0, grad_bias = 0;
    fast::ScaleBiasBackward(Data<float>(grad_out), Data<float>(s.y2), w[kScale].item<float>(),
                            Data<T>(grad_y2), b * l * c, &grad_scale, &grad_bias);
    g.params[kScale].fill_(grad_scale);
    g.params[kBias].fill_(grad_bias);
  } else {
    folded_out = grad_out.clone();
    fast::FoldEdges(Data<float>(folded_out), out_rows, plan.padding);
    fast::NormMishBackward(Data<float>(folded_out), out_rows, Data<float>(s.y2),
                           Data<float>(s.mean2), Data<float>(s.rstd2), Data<float>(s.slope2),
                           Data<float>(w[kGain2]), Data<T>(grad_y2), Data<float>(g.params[kGain2]),
                           Data<float>(g.params[kBeta2]), nullptr);
  }
  conv2.BackwardWeights(s.a1.data_ptr(), grad_y2.data_ptr(), g.params[kW2], g.params[kB2]);
  torch::Tensor grad_a1 = Empty({b, l + 2 * p, c});
  conv2.BackwardData(grad_y2.data_ptr(), w[kW2], plan.packed2, Data<float>(grad_a1));
  fast::FoldEdges(Data<float>(grad_a1), mid_rows, plan.padding);

  // First half: grad of y1 (and of the embedding bias), then conv1's weights and input.
  torch::Tensor grad_y1 = Empty({b, l, c}, call.bf16);
  if (plan.final_block) {
    fast::CompactInterior(Data<float>(grad_a1), mid_rows, Data<T>(grad_y1), Data<float>(g.e));
  } else {
    fast::NormMishBackward(Data<float>(grad_a1), mid_rows, Data<float>(s.y1), Data<float>(s.mean1),
                           Data<float>(s.rstd1), Data<float>(s.slope1), Data<float>(w[kGain1]),
                           Data<T>(grad_y1), Data<float>(g.params[kGain1]),
                           Data<float>(g.params[kBeta1]), Data<float>(g.e));
  }
  conv1.BackwardWeights(s.conv1_input.data_ptr(), grad_y1.data_ptr(), g.params[kW1], g.params[kB1]);
  if (want_x) {
    g.x_pad = Empty({b, l + 2 * p, plan.in});
    conv1.BackwardData(grad_y1.data_ptr(), w[kW1], plan.packed1, Data<float>(g.x_pad));
    if (plan.skip)
      fast::AddInterior(Data<float>(folded_out), out_rows, Data<float>(g.x_pad), in_rows);
  }
  return g;
}

// The autograd node of one block: inputs x_pad, e and the block's parameters; output the next
// block's padded input (or the network's output after the final block).
class BlockFunction : public torch::autograd::Function<BlockFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x_pad,
                               const torch::Tensor& e, torch::TensorList params,
                               const BlockCall* call) {
    BlockBuffers s = BlockForward(*call, x_pad, e);
    ctx->saved_data["call"] = reinterpret_cast<int64_t>(call->plan);
    ctx->saved_data["batch"] = call->batch;
    ctx->saved_data["length"] = call->length;
    ctx->saved_data["out_pad"] = call->out_pad;
    ctx->saved_data["bf16"] = call->bf16;
    ctx->saved_data["n_params"] = static_cast<int64_t>(params.size());
    std::vector<torch::Tensor> kept = {s.conv1_input, s.y1, s.a1, s.y2};
    if (!call->plan->final_block) {
      kept.insert(kept.end(), {s.mean1, s.rstd1, s.slope1, s.mean2, s.rstd2, s.slope2});
    }
    ctx->saved_data["buffers"] = kept;
    return s.out;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grad_outputs) {
    BlockCall call{reinterpret_cast<Plan*>(ctx->saved_data["call"].toInt()),
                   ctx->saved_data["batch"].toInt(),
                   ctx->saved_data["length"].toInt(),
                   ctx->saved_data["out_pad"].toInt(),
                   ctx->saved_data["bf16"].toBool(),
                   nullptr,
                   false};
    const std::vector<torch::Tensor> kept = ctx->saved_data["buffers"].toTensorVector();
    BlockBuffers s;
    s.conv1_input = kept[0];
    s.y1 = kept[1];
    s.a1 = kept[2];
    s.y2 = kept[3];
    if (kept.size() > 4) {
      s.mean1 = kept[4];
      s.rstd1 = kept[5];
      s.slope1 = kept[6];
      s.mean2 = kept[7];
      s.rstd2 = kept[8];
      s.slope2 = kept[9];
    }
    const torch::Tensor grad_out = grad_outputs[0].contiguous();
    const bool want_x = ctx->needs_input_grad(0);
    BlockGrads g = call.bf16 ? BlockBackwardAs<Bf16>(call, s, grad_out, want_x)
                             : BlockBackwardAs<float>(call, s, grad_out, want_x);
    torch::autograd::variable_list result = {g.x_pad, g.e};
    result.insert(result.end(), g.params.begin(), g.params.end());
    result.emplace_back();  // the BlockCall
    return result;
  }
};

// x [B, L, D] → [B, L + 2p, D] with the edge rows of `mode`, by LibTorch ops (autograd folds).
torch::Tensor PadTime(const torch::Tensor& x, int64_t pad, Padding mode) {
  if (pad == 0) return x.contiguous();
  const int64_t l = x.size(1);
  if (mode == Padding::kZeros) {
    return torch::constant_pad_nd(x, {0, 0, pad, pad}).contiguous();
  }
  torch::Tensor index = torch::arange(-pad, l + pad, torch::kLong);
  index = mode == Padding::kReplicate ? index.clamp(0, l - 1) : index.remainder(l);
  return x.index_select(1, index);
}

}  // namespace

FastEqNetImpl::FastEqNetImpl(const EqNetOptions& options, int64_t state_dim)
    : EqNetImpl(options, state_dim) {
  const std::vector<int64_t> kernels = EqNetKernels(options);
  for (size_t i = 0; i < blocks_.size(); ++i) {
    auto plan = std::make_unique<BlockPlan>();
    const bool first = i == 0, last = i + 1 == blocks_.size();
    plan->in = first ? state_dim * (1 + 2 * options.fourier_features) : options.channels;
    plan->out = last ? state_dim : options.channels;
    plan->kernel = kernels[i];
    plan->final_block = last;
    plan->skip = plan->in == plan->out;
    plan->padding = options.padding;
    auto named = blocks_[i]->named_parameters(true);
    for (const char* name : {"conv1.weight", "conv1.bias", "conv2.weight", "conv2.bias"}) {
      plan->params.push_back(named[name]);
    }
    if (last) {
      plan->params.push_back(named["scale"]);
      plan->params.push_back(named["bias"]);
    } else {
      for (const char* name : {"norm1.gain", "norm1.bias", "norm2.gain", "norm2.bias"}) {
        plan->params.push_back(named[name]);
      }
    }
    plan->emb_weight = named["emb_linear.weight"];
    plan->emb_bias = named["emb_linear.bias"];
    plans_.push_back(std::move(plan));
  }
}

FastEqNetImpl::~FastEqNetImpl() = default;

torch::Tensor FastEqNetImpl::forward(const torch::Tensor& x, const torch::Tensor& t) {
  const bool bf16 = Bf16Compute();
  const int64_t batch = x.size(0), length = x.size(1);
  const torch::Tensor emb = Mish(time_mlp_(t));
  const torch::Tensor features = StateFourierFeatures(Float32(x), options_.fourier_features);
  torch::Tensor h = PadTime(features, plans_[0]->pad(), options_.padding);
  torch::Tensor encoding;  // [length, C], this call's (the member may change under another's).
  if (options_.positional_encoding != PositionalEncoding::kNone) {
    std::lock_guard<std::mutex> lock(positional_encoding_mutex_);
    if (!positional_encoding_.defined() || positional_encoding_.size(0) != length) {
      positional_encoding_ = (options_.positional_encoding == PositionalEncoding::kReleased
                                  ? ReleasedPositionalEncoding(options_.channels, length)
                                  : StandardPositionalEncoding(options_.channels, length))
                                 .t()
                                 .contiguous();
    }
    encoding = positional_encoding_;
  }
  const bool record = torch::GradMode::is_enabled();
  for (size_t i = 0; i < plans_.size(); ++i) {
    Plan& plan = *plans_[i];
    const torch::Tensor e =
        Float32(torch::linear(emb, plan.emb_weight, plan.emb_bias)).contiguous();
    const BlockCall call{&plan,  batch,
                         length, i + 1 < plans_.size() ? plans_[i + 1]->pad() : 0,
                         bf16,   i == 0 && encoding.defined() ? Data<float>(encoding) : nullptr,
                         record};
    if (record) {
      h = BlockFunction::apply(h, e, torch::TensorList(plan.params), &call);
    } else {
      h = BlockForward(call, h.contiguous(), e).out;
    }
  }
  return h;
}

}  // namespace stitchlab::planner
