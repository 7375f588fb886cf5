#pragma once

#include <cstdint>

#include "worker/planner/fast/onednn_conv.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner::fast {

// Where a convolution reads its input: torch::nn::Conv1d's kernel, stride and zero padding.
struct ConvGeometry {
  int64_t kernel = 1, stride = 1, pad_left = 0, pad_right = 0;
};

// One convolution layer of a time-major network, run as oneDNN primitives (onednn_conv.h):
// x [B, L, in] → [B, L_out, out] float32, with L_out as torch's Conv1d gives it. The node
// writes the zero-padded input itself (its one copy of x, kept for the weight gradient), packs
// the weights once per change of the weight tensor, and records one autograd node for x,
// weight and bias when grad mode is on. Under BF16 compute (precision.h) it reads bfloat16
// input and weights and writes float32. Threads may call it side by side (each packs its own
// copy of the weights); the layer must outlive the autograd graphs that use it.
class TimeMajorConv {
 public:
  explicit TimeMajorConv(ConvGeometry geometry) : geometry_(geometry) {}
  TimeMajorConv(TimeMajorConv&&) noexcept = default;

  // weight [out, in, kernel] and bias [out] float32; x float32 or bfloat16, any strides.
  torch::Tensor operator()(const torch::Tensor& x, const torch::Tensor& weight,
                           const torch::Tensor& bias);

  const ConvGeometry& geometry() const { return geometry_; }
  PackedWeights& packed() { return packed_; }

 private:
  ConvGeometry geometry_;
  PackedWeights packed_;
};

}  // namespace stitchlab::planner::fast
