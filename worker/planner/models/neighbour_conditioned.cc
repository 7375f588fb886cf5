#include "worker/planner/models/neighbour_conditioned.h"

namespace stitchlab::planner {

NeighbourConditionedImpl::NeighbourConditionedImpl(std::shared_ptr<DenoiserImpl> backbone,
                                                   int64_t overlap)
    : backbone_(register_module("backbone", std::move(backbone))), overlap_(overlap) {}

torch::Tensor NeighbourConditionedImpl::forward(const torch::Tensor& x, const torch::Tensor& t) {
  const int64_t h = x.size(1);
  return ConditionedForward(x, t,
                            torch::cat({x.slice(1, 0, overlap_), x.slice(1, h - overlap_)}, 1));
}

torch::Tensor NeighbourConditionedImpl::ConditionedForward(const torch::Tensor& x,
                                                           const torch::Tensor& t,
                                                           const torch::Tensor& neighbours) {
  const torch::Tensor input = torch::cat(
      {neighbours.slice(1, 0, overlap_), x, neighbours.slice(1, overlap_, 2 * overlap_)}, 1);
  return backbone_->forward(input, t).slice(1, overlap_, overlap_ + x.size(1));
}

}  // namespace stitchlab::planner
