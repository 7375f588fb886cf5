#pragma once

#include <cstdint>
#include <memory>

#include "worker/planner/models/denoiser.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {

// CompDiffuser's chunk network (Luo et al. 2025, as the paper's appendix "baseline" modifies
// it): a backbone on horizon + 2N states that reads a chunk [batch, horizon, D] between its
// neighbours' overlapping states, [previous chunk's last N | chunk | next chunk's first N], and
// returns the chunk's part of its output. Conditioning by context rather than by encoders: the
// backbone sees the neighbours' states beside the chunk's own noisy copy of them. One thread at
// a time.
class NeighbourConditionedImpl : public DenoiserImpl {
 public:
  // `backbone` is built for horizon + 2·overlap states.
  NeighbourConditionedImpl(std::shared_ptr<DenoiserImpl> backbone, int64_t overlap);
  // A chunk on its own: its own first and last N states stand in for its neighbours'.
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& t) override;
  torch::Tensor ConditionedForward(const torch::Tensor& x, const torch::Tensor& t,
                                   const torch::Tensor& neighbours) override;
  int64_t neighbour_overlap() const override { return overlap_; }
  int64_t receptive_field() const override { return backbone_->receptive_field(); }

 private:
  std::shared_ptr<DenoiserImpl> backbone_;
  int64_t overlap_;
};

}  // namespace stitchlab::planner
