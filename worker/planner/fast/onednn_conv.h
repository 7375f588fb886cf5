#pragma once

#include <cstdint>
#include <memory>

#include "worker/planner/torch.h"

namespace stitchlab::planner::fast {

// The shape of one "valid" 1D convolution in time-major (oneDNN nwc) layout: input [batch,
// padded_length, in] with padded_length = (length − 1)·stride + kernel, output [batch, length,
// out]. The padding itself is the caller's: it writes the edges of the input buffer.
struct ConvShape {
  int64_t batch = 0, in = 0, out = 0, kernel = 0, length = 0;
  bool bf16 = false;  // bfloat16 input, weights and output gradient; f32 output and gradients.
  int64_t stride = 1;
  int64_t padded_length() const { return (length - 1) * stride + kernel; }
};

// A torch Conv1d weight [out, in, kernel] (f32) reordered into the layouts the convolution
// primitives want, refreshed only when the weight tensor changes (its version counter), so that
// sampling packs the weights once per job and training once per optimiser step. One per layer;
// threads that run the layer side by side each keep their own packed copy.
class PackedWeights {
 public:
  PackedWeights();
  ~PackedWeights();
  PackedWeights(PackedWeights&&) noexcept;
  PackedWeights& operator=(PackedWeights&&) noexcept;

 private:
  friend class Conv1dPrimitives;
  struct State;
  std::unique_ptr<State> state_;
};

// The oneDNN forward, backward-data and backward-weights primitives of one ConvShape, created
// once and shared by every layer of that shape that runs on the same thread (Get caches them per
// thread and torch thread count: a primitive is never executed by two threads at once).
// Buffers are raw pointers into contiguous tensors of the stated layouts; an `input` is
// bfloat16 when shape.bf16, as is `grad_output` given to the backward calls. Execution uses the
// calling thread's OpenMP thread count (torch::set_num_threads).
class Conv1dPrimitives {
 public:
  static const Conv1dPrimitives& Get(const ConvShape& shape);
  ~Conv1dPrimitives();

  // output [B, L, out] f32 = conv(input [B, Lp, in]) + bias.
  void Forward(const void* input, const torch::Tensor& weight, const torch::Tensor& bias,
               PackedWeights& packed, float* output) const;
  // grad_input [B, Lp, in] f32 (overwritten) from grad_output [B, L, out].
  void BackwardData(const void* grad_output, const torch::Tensor& weight, PackedWeights& packed,
                    float* grad_input) const;
  // grad_weight [out, in, kernel] and grad_bias [out], f32 contiguous, overwritten.
  void BackwardWeights(const void* input, const void* grad_output, torch::Tensor& grad_weight,
                       torch::Tensor& grad_bias) const;

  const ConvShape& shape() const { return shape_; }
  // Unique in the process (an address may be reused once a thread's primitives are gone).
  uint64_t id() const { return id_; }

 private:
  explicit Conv1dPrimitives(const ConvShape& shape);
  struct Impl;
  ConvShape shape_;
  uint64_t id_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace stitchlab::planner::fast
