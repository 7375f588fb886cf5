#pragma once

#include <initializer_list>

#include "worker/planner/torch.h"

// Small helpers of the fast networks' autograd nodes (fast_eqnet.cc, fast_unet.cc,
// time_major_conv.cc).
namespace stitchlab::planner::fast {

// A contiguous tensor's data as the element type a kernel reads (bfloat16 as its raw bits).
template <typename T>
T* Data(const torch::Tensor& t) {
  return reinterpret_cast<T*>(t.data_ptr());
}

// An uninitialised float32 (or bfloat16) buffer.
inline torch::Tensor Empty(std::initializer_list<int64_t> sizes, bool bf16 = false) {
  return torch::empty(sizes,
                      torch::TensorOptions().dtype(bf16 ? torch::kBFloat16 : torch::kFloat32));
}

}  // namespace stitchlab::planner::fast
