#include "worker/planner/analysis/flop_count.h"

#include <ATen/record_function.h>

#include <cstring>

namespace stitchlab::planner {
namespace {

thread_local std::vector<CountedOp>* counting = nullptr;

int64_t First(const c10::IValue& list) { return list.toIntVector().at(0); }

// Fills the convolution fields from (input, weight, stride, padding, dilation, transposed,
// output_padding, groups) as aten::convolution and aten::convolution_backward take them.
void ConvShape(const at::Tensor& input, const at::Tensor& weight, const c10::IValue& stride,
               const c10::IValue& padding, const c10::IValue& dilation, bool transposed,
               const c10::IValue& output_padding, int64_t groups, CountedOp& op) {
  op.batch = input.size(0);
  op.kernel = weight.size(2);
  op.in_length = input.size(2);
  op.stride = First(stride);
  op.groups = groups;
  op.transposed = transposed;
  const int64_t pad = First(padding), dil = First(dilation);
  if (transposed) {  // weight [in, out / groups, k]
    op.in = weight.size(0);
    op.out = weight.size(1) * groups;
    op.out_length = (op.in_length - 1) * op.stride - 2 * pad + dil * (op.kernel - 1) +
                    First(output_padding) + 1;
  } else {  // weight [out, in / groups, k]
    op.out = weight.size(0);
    op.in = weight.size(1) * groups;
    op.out_length = (op.in_length + 2 * pad - dil * (op.kernel - 1) - 1) / op.stride + 1;
  }
}

double ConvFlops(const CountedOp& op) {
  const int64_t positions = op.transposed ? op.in_length : op.out_length;
  return 2.0 * op.batch * positions * op.in * op.out / op.groups * op.kernel;
}

std::unique_ptr<at::ObserverContext> OnStart(const at::RecordFunction& fn) {
  if (counting == nullptr) return nullptr;
  const char* name = fn.name();
  const auto inputs = fn.inputs();
  CountedOp op;
  if (std::strcmp(name, "aten::convolution") == 0 && inputs.size() >= 9) {
    op.kind = CountedOp::Kind::kConv;
    ConvShape(inputs[0].toTensor(), inputs[1].toTensor(), inputs[3], inputs[4], inputs[5],
              inputs[6].toBool(), inputs[7], inputs[8].toInt(), op);
    op.flops = ConvFlops(op);
  } else if (std::strcmp(name, "aten::convolution_backward") == 0 && inputs.size() >= 11) {
    // (grad_output, input, weight, bias_sizes, stride, padding, dilation, transposed,
    //  output_padding, groups, output_mask)
    op.kind = CountedOp::Kind::kConvBackward;
    ConvShape(inputs[1].toTensor(), inputs[2].toTensor(), inputs[4], inputs[5], inputs[6],
              inputs[7].toBool(), inputs[8], inputs[9].toInt(), op);
    const c10::List<bool> mask = inputs[10].toBoolList();
    op.grad_input = mask.get(0);
    op.grad_weight = mask.get(1);
    op.flops = ConvFlops(op) * ((op.grad_input ? 1 : 0) + (op.grad_weight ? 1 : 0));
  } else if (std::strcmp(name, "aten::mm") == 0 || std::strcmp(name, "aten::addmm") == 0 ||
             std::strcmp(name, "aten::bmm") == 0 || std::strcmp(name, "aten::baddbmm") == 0) {
    const bool add = name[6] == 'a' || (name[6] == 'b' && name[7] == 'a');
    const at::Tensor& a = inputs[add ? 1 : 0].toTensor();
    const at::Tensor& b = inputs[add ? 2 : 1].toTensor();
    op.kind = CountedOp::Kind::kMatmul;
    const bool batched = a.dim() == 3;
    op.batch = batched ? a.size(0) : 1;
    op.m = a.size(batched ? 1 : 0);
    op.k = a.size(batched ? 2 : 1);
    op.n = b.size(batched ? 2 : 1);
    op.flops = 2.0 * op.batch * op.m * op.k * op.n;
  } else {
    return nullptr;
  }
  counting->push_back(op);
  return nullptr;
}

}  // namespace

std::vector<CountedOp> CountOps(const std::function<void()>& run) {
  std::vector<CountedOp> ops;
  counting = &ops;
  const at::CallbackHandle handle =
      at::addThreadLocalCallback(at::RecordFunctionCallback(&OnStart).needsInputs(true).scopes(
          {at::RecordScope::FUNCTION, at::RecordScope::BACKWARD_FUNCTION}));
  try {
    run();
  } catch (...) {
    at::removeCallback(handle);
    counting = nullptr;
    throw;
  }
  at::removeCallback(handle);
  counting = nullptr;
  return ops;
}

double TotalFlops(const std::vector<CountedOp>& ops) {
  double total = 0;
  for (const CountedOp& op : ops) total += op.flops;
  return total;
}

}  // namespace stitchlab::planner
