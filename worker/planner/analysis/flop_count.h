#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace stitchlab::planner {

// One convolution or matrix product that LibTorch dispatched, with its shape.
struct CountedOp {
  enum class Kind {
    kConv,          // aten::convolution (forward), transposed or not
    kConvBackward,  // aten::convolution_backward: input and weight gradients as asked
    kMatmul,        // aten::mm / addmm / bmm / baddbmm: [batch ×] [m, k] · [k, n]
  };
  Kind kind = Kind::kConv;
  // Convolutions: batch, in, out channels, kernel, input and output length, stride, groups,
  // transposed; for kConvBackward, which of the two gradients it computed.
  int64_t batch = 1, in = 0, out = 0, kernel = 0, in_length = 0, out_length = 0, stride = 1,
          groups = 1;
  bool transposed = false, grad_input = false, grad_weight = false;
  // Matrix products: batch · m·k·n.
  int64_t m = 0, k = 0, n = 0;
  double flops = 0;  // 2 per multiply-add.
};

// The convolutions and matrix products run by `run` on this thread (autograd's backward
// included), counted from the shapes LibTorch saw (RecordFunction callbacks), in order.
// Element-wise work is not counted. A convolution's FLOPs: 2·batch·out_length·out·(in/groups)·
// kernel per output (the transposed case by its input length); its backward adds that once for
// each gradient computed. Not re-entrant: one counter at a time per thread.
std::vector<CountedOp> CountOps(const std::function<void()>& run);

double TotalFlops(const std::vector<CountedOp>& ops);

}  // namespace stitchlab::planner
