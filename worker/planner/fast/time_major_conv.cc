#include "worker/planner/fast/time_major_conv.h"

#include "worker/planner/fast/buffers.h"
#include "worker/planner/precision.h"

namespace stitchlab::planner::fast {
namespace {

// What one call fixes: the primitive's shape and the zero rows around x that it reads.
struct ConvCall {
  ConvShape shape;
  int64_t length = 0, pad_left = 0, pad_right = 0;  // pad_right: at most the geometry's
};

ConvCall CallFor(const ConvGeometry& g, int64_t batch, int64_t length, int64_t in, int64_t out,
                 bool bf16) {
  const int64_t out_length = (length + g.pad_left + g.pad_right - g.kernel) / g.stride + 1;
  TORCH_CHECK(out_length > 0, "a convolution of kernel ", g.kernel, " has no output on ", length,
              " steps");
  ConvCall call{ConvShape{batch, in, out, g.kernel, out_length, bf16, g.stride}, length, g.pad_left,
                0};
  // Stride 2 over an even length reads one zero row fewer on the right than torch pads.
  call.pad_right = call.shape.padded_length() - g.pad_left - length;
  TORCH_CHECK(call.pad_right >= 0 && call.pad_right <= g.pad_right, "a convolution of kernel ",
              g.kernel, " and stride ", g.stride, " would leave input rows of ", length, " unread");
  return call;
}

// x's rows between the call's zero rows, in the primitive's input type.
torch::Tensor PaddedInput(const torch::Tensor& x, const ConvCall& call) {
  const torch::ScalarType type = call.shape.bf16 ? torch::kBFloat16 : torch::kFloat32;
  if (call.pad_left == 0 && call.pad_right == 0) return x.to(type).contiguous();
  const ConvShape& s = call.shape;
  torch::Tensor padded = Empty({s.batch, s.padded_length(), s.in}, s.bf16);
  if (call.pad_left > 0) padded.narrow(1, 0, call.pad_left).zero_();
  if (call.pad_right > 0) padded.narrow(1, call.pad_left + call.length, call.pad_right).zero_();
  padded.narrow(1, call.pad_left, call.length).copy_(x);
  return padded;
}

struct ForwardResult {
  torch::Tensor input, output;  // input: the padded copy that the weight gradient reads
};

ForwardResult Forward(TimeMajorConv& layer, const ConvCall& call, const torch::Tensor& x,
                      const torch::Tensor& weight, const torch::Tensor& bias) {
  ForwardResult r;
  r.input = PaddedInput(x, call);
  r.output = Empty({call.shape.batch, call.shape.length, call.shape.out});
  Conv1dPrimitives::Get(call.shape)
      .Forward(r.input.data_ptr(), weight, bias, layer.packed(), Data<float>(r.output));
  return r;
}

ConvCall CallOf(const TimeMajorConv& layer, const torch::Tensor& x, const torch::Tensor& weight,
                bool bf16) {
  return CallFor(layer.geometry(), x.size(0), x.size(1), x.size(2), weight.size(0), bf16);
}

class ConvFunction : public torch::autograd::Function<ConvFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x,
                               const torch::Tensor& weight, const torch::Tensor& bias,
                               TimeMajorConv* layer, bool bf16) {
    const ConvCall call = CallOf(*layer, x, weight, bf16);
    ForwardResult r = Forward(*layer, call, x, weight, bias);
    ctx->save_for_backward({weight});
    ctx->saved_data["input"] = r.input;
    ctx->saved_data["layer"] = reinterpret_cast<int64_t>(layer);
    ctx->saved_data["length"] = x.size(1);
    ctx->saved_data["bf16"] = bf16;
    return r.output;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    auto* layer = reinterpret_cast<TimeMajorConv*>(ctx->saved_data["layer"].toInt());
    const torch::Tensor weight = ctx->get_saved_variables()[0];
    const torch::Tensor input = ctx->saved_data["input"].toTensor();
    const bool bf16 = ctx->saved_data["bf16"].toBool();
    const ConvCall call =
        CallFor(layer->geometry(), input.size(0), ctx->saved_data["length"].toInt(), input.size(2),
                weight.size(0), bf16);
    const torch::Tensor grad_out =
        grads[0].to(bf16 ? torch::kBFloat16 : torch::kFloat32).contiguous();
    const Conv1dPrimitives& primitives = Conv1dPrimitives::Get(call.shape);
    torch::Tensor grad_weight, grad_bias;  // not wanted by an input's gradient alone (analysis)
    if (ctx->needs_input_grad(1) || ctx->needs_input_grad(2)) {
      grad_weight = torch::empty_like(weight);
      grad_bias = Empty({call.shape.out});
      primitives.BackwardWeights(input.data_ptr(), grad_out.data_ptr(), grad_weight, grad_bias);
    }
    torch::Tensor grad_x;
    if (ctx->needs_input_grad(0)) {
      grad_x = Empty({call.shape.batch, call.shape.padded_length(), call.shape.in});
      primitives.BackwardData(grad_out.data_ptr(), weight, layer->packed(), Data<float>(grad_x));
      if (grad_x.size(1) != call.length) grad_x = grad_x.narrow(1, call.pad_left, call.length);
    }
    return {grad_x, grad_weight, grad_bias, torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

torch::Tensor TimeMajorConv::operator()(const torch::Tensor& x, const torch::Tensor& weight,
                                        const torch::Tensor& bias) {
  TORCH_CHECK(x.dim() == 3 && weight.dim() == 3 && x.size(2) == weight.size(1) &&
                  weight.size(2) == geometry_.kernel && bias.defined() && weight.is_contiguous() &&
                  weight.scalar_type() == torch::kFloat32,
              "a time-major convolution takes x [B, L, in] and a contiguous float32 weight [out, "
              "in, kernel] with its bias");
  const bool bf16 = Bf16Compute();
  if (torch::GradMode::is_enabled() &&
      (x.requires_grad() || weight.requires_grad() || bias.requires_grad())) {
    return ConvFunction::apply(x, weight, bias, this, bf16);
  }
  return Forward(*this, CallOf(*this, x, weight, bf16), x, weight, bias).output;
}

}  // namespace stitchlab::planner::fast
