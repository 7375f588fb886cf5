#pragma once

#include <cstdint>

#include "worker/planner/models/dit.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {

// The DiT on the fast path: the same module tree, parameters and initialisation as DiTImpl
// (checkpoints and seeds carry over), computed with
// - every linear layer's products, forward and backward, through oneDNN's sgemm
//   (fast/dense.h), where LibTorch's float32 route is OpenBLAS at half its rate;
// - attention as one node (fast/attention.h): per (sample, head) its products in place through
//   strides and its softmax in cache, the pairs over the torch threads;
// - the adaLN modulation and the gated residuals as single multiply-adds, the MLP's GELU as
//   one vectorised pass each way (fast/fused_ops.h).
// Under BF16 compute the linear layers' products read bfloat16 and write float32 (oneDNN's
// matmul), and everything else stays float32. Autograd works as for DiTImpl.
class FastDiTImpl : public DiTImpl {
 public:
  FastDiTImpl(const DiTOptions& options, int64_t state_dim, int64_t horizon);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& t) override;

 private:
  torch::Tensor Block(const DiTBlockImpl& block, const torch::Tensor& x,
                      const torch::Tensor& c) const;
  torch::Tensor Attend(const DiTBlockImpl& block, const torch::Tensor& h) const;
};
TORCH_MODULE(FastDiT);

}  // namespace stitchlab::planner
