#pragma once

#include <ATen/autocast_mode.h>

namespace stitchlab::planner {

// Scoped BF16 compute on the CPU (LibTorch's CPU autocast): inside the scope, convolutions,
// linear layers and matrix products run in bfloat16 (AVX-512-BF16 / AMX kernels where the CPU
// has them) and everything else, parameters, optimiser state and losses included, stays
// float32. Autocast is per thread: open the scope on the thread that calls the model; the
// backward pass follows the dtypes the forward recorded. Disabled, the scope does nothing.
class ScopedBf16Compute {
 public:
  explicit ScopedBf16Compute(bool enabled) : enabled_(enabled) {
    if (!enabled_) return;
    was_enabled_ = at::autocast::is_cpu_enabled();
    previous_dtype_ = at::autocast::get_autocast_cpu_dtype();
    at::autocast::set_autocast_cpu_dtype(at::kBFloat16);
    at::autocast::set_cpu_enabled(true);
  }
  ~ScopedBf16Compute() {
    if (!enabled_) return;
    at::autocast::set_cpu_enabled(was_enabled_);
    at::autocast::set_autocast_cpu_dtype(previous_dtype_);
    // Casts of the weights are cached for the scope; they go stale once the optimiser steps.
    if (!was_enabled_) at::autocast::clear_cache();
  }
  ScopedBf16Compute(const ScopedBf16Compute&) = delete;
  ScopedBf16Compute& operator=(const ScopedBf16Compute&) = delete;

 private:
  bool enabled_;
  bool was_enabled_ = false;
  at::ScalarType previous_dtype_ = at::kBFloat16;
};

// Whether the calling thread computes under BF16 (a ScopedBf16Compute is open on it): the fast
// path's kernels ask, where LibTorch's ops follow autocast themselves.
inline bool Bf16Compute() {
  return at::autocast::is_cpu_enabled() && at::autocast::get_autocast_cpu_dtype() == at::kBFloat16;
}

}  // namespace stitchlab::planner
