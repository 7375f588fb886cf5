#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "worker/planner/models/eqnet.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {

// Eq-Net on the fast path: the same module tree, parameters and initialisation as EqNetImpl
// (so a checkpoint of either loads in both, and equal seeds give equal weights), with a forward
// and backward written for the CPU instead of composed from LibTorch ops:
// - activations stay time-major [batch, horizon, channels] from input to output, so no block
//   transposes, and each convolution runs as one oneDNN primitive (nwc) on a buffer whose edge
//   rows its producer has already written (replicate, circular or zero padding: no pad copy);
// - LayerNorm, Mish, the time-embedding bias and the residual are one pass forward and one
//   backward (fast/fused_ops.h);
// - convolution weights are packed into oneDNN's layout once per change of the weights, i.e.
//   once per optimiser step in training and once per job in sampling;
// - under BF16 compute (planner/precision.h) the convolutions read bfloat16 activations and
//   weights and write float32; normalisations, activations and the residual stream stay float32.
// The time MLP and the per-block embedding projections stay LibTorch modules (tiny). Autograd
// works as for EqNetImpl, with respect to x and every parameter; without grad mode no
// intermediate is kept. Threads may run forward and backward side by side (each packs its own
// copy of the weights).
class FastEqNetImpl : public EqNetImpl {
 public:
  FastEqNetImpl(const EqNetOptions& options, int64_t state_dim);
  ~FastEqNetImpl() override;
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& t) override;

  struct BlockPlan;  // fast_eqnet.cc: one block's shapes, parameters and packed weights.

 private:
  std::vector<std::unique_ptr<BlockPlan>> plans_;
  std::mutex positional_encoding_mutex_;
  torch::Tensor positional_encoding_;  // guarded: [horizon, C] time-major, the last horizon seen.
};
TORCH_MODULE(FastEqNet);

}  // namespace stitchlab::planner
