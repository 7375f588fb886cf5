#pragma once

#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "worker/planner/analysis/flop_count.h"

namespace stitchlab::bench {

// The fastest kernel this machine offers for one convolution or matrix product, at the calling
// thread's torch thread count: for convolutions oneDNN's primitives called directly (forward,
// backward-data, backward-weights, layouts of oneDNN's choice; deconvolution for a transposed
// convolution) and LibTorch's own convolution;
// for matrix products OpenBLAS (through at::mm) and oneDNN's GEMM. In bfloat16 the inputs are
// bfloat16 and the accumulation float32.
struct KernelRate {
  double gflops = 0;
  std::string kernel;  // which one was fastest, e.g. "onednn-conv", "openblas-sgemm"
};

// Measures and memoises kernel rates per (shape, precision, threads); a model's roofline is
// then the rate at which its counted ops would run if each ran at its shape's fastest kernel.
class Roofline {
 public:
  KernelRate Rate(const planner::CountedOp& op, bool bf16);
  // Σ flops / Σ (op flops / op rate) over `ops`: GFLOP/s.
  double ModelRate(const std::vector<planner::CountedOp>& ops, bool bf16);

 private:
  std::map<std::string, KernelRate> rates_;
};

}  // namespace stitchlab::bench
