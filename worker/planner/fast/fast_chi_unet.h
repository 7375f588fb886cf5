#pragma once

#include <cstdint>
#include <memory>

#include "worker/planner/models/chi_unet.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {

namespace fast {
class TimeMajorLevels;  // fast/unet_blocks.h
}  // namespace fast

// Chi's conditional U-Net (Diffusion Policy's backbone) on the fast path: the same module tree,
// parameters and initialisation as ChiUNetImpl (checkpoints and seeds carry over), with its
// levels computed time-major [batch, horizon, channels] as FastUNetImpl computes Janner's
// (fast/unet_blocks.h): oneDNN convolutions with packed weights, the upsampling as one
// convolution to its two output phases, and each conv block's GroupNorm, Mish and FiLM
// (scale · h + bias) one pass forward and one backward. Every block's FiLM projection is one
// matrix product. The time embedding and the observation encoder are the reference's.
// Autograd works as for ChiUNetImpl; threads may run forward and backward side by side.
class FastChiUNetImpl : public ChiUNetImpl {
 public:
  FastChiUNetImpl(const ChiUNetOptions& options, int64_t state_dim);
  ~FastChiUNetImpl() override;

 protected:
  torch::Tensor Run(const torch::Tensor& x, const torch::Tensor& emb) override;

 private:
  std::unique_ptr<fast::TimeMajorLevels> levels_;  // the levels, on this module's parameters
};
TORCH_MODULE(FastChiUNet);

}  // namespace stitchlab::planner
