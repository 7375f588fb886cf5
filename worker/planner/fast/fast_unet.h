#pragma once

#include <cstdint>
#include <memory>

#include "worker/planner/models/unet.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {

namespace fast {
class TimeMajorLevels;  // fast/unet_blocks.h
}  // namespace fast

// Janner's U-Net on the fast path: the same module tree, parameters and initialisation as
// UNetImpl (checkpoints and seeds carry over), computed time-major [batch, horizon, channels]
// from input to output:
// - every convolution runs as oneDNN primitives (fast/time_major_conv.h) with weights packed
//   once per change, where LibTorch's reorders its activations and weights on every call; the
//   stride-2 downsampling directly, the transposed-convolution upsampling as one ordinary
//   convolution to its two output phases, which interleave into the doubled horizon as a view;
// - each conv block's GroupNorm, Mish and time-embedding bias are one pass forward and one
//   backward (fast/fused_ops.h), where the reference runs three LibTorch ops;
// - the blocks' time-embedding projections are one matrix product, the 1×1 convolutions
//   matrix products over rows;
// - without grad mode, the weights derived from parameters (the phases, the joint projection)
//   are made once per change of the parameters, as the convolutions' packed weights are.
// Under BF16 compute the convolutions read bfloat16 and write float32. Autograd works as for
// UNetImpl; threads may run forward and backward side by side.
class FastUNetImpl : public UNetImpl {
 public:
  FastUNetImpl(const UNetOptions& options, int64_t state_dim);
  ~FastUNetImpl() override;
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& t) override;

 private:
  std::unique_ptr<fast::TimeMajorLevels> levels_;  // the network, on this module's parameters
};
TORCH_MODULE(FastUNet);

}  // namespace stitchlab::planner
