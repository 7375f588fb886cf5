#pragma once

#include <cstdint>
#include <vector>

#include "worker/planner/models/unet.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {

// Janner's U-Net on the fast path: the same module tree, parameters and initialisation as
// UNetImpl (checkpoints and seeds carry over), with each conv block's GroupNorm, Mish and
// time-embedding bias fused into one pass forward and one backward (fast/fused_ops.h), where the
// reference runs three LibTorch ops and LibTorch's Mish (two transcendental functions per
// element) takes a third of a train step. The blocks' time-embedding projections are one matrix
// product, and the transposed-convolution upsampling runs as one ordinary convolution over its
// two output phases (LibTorch's transposed convolution takes its slow path). The other
// convolutions, the skips, the downsampling and the time MLP are LibTorch's, as in the
// reference. Autograd works as for UNetImpl.
class FastUNetImpl : public UNetImpl {
 public:
  FastUNetImpl(const UNetOptions& options, int64_t state_dim);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& t) override;

  // A conv block's tensors: Conv1d weight and bias, GroupNorm gain and bias, and its groups.
  struct ConvBlockParams {
    torch::Tensor weight, bias, gain, beta;
    int64_t groups = 1;
  };
  struct ResidualParams {
    ConvBlockParams block1, block2;
    torch::Tensor emb_weight, emb_bias, residual_weight, residual_bias;  // residual: if in ≠ out
    int64_t emb_offset = 0;  // its projection's first column in the joint projection
  };

 private:
  std::vector<ResidualParams> down_, mid_, up_;
  ConvBlockParams final_block_;
  torch::Tensor final_weight_, final_bias_;              // the closing 1×1 convolution
  std::vector<torch::Tensor> emb_weights_, emb_biases_;  // every block's, in emb_offset order
};
TORCH_MODULE(FastUNet);

}  // namespace stitchlab::planner
