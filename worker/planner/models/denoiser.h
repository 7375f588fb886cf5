#pragma once

#include "worker/planner/torch.h"

namespace stitchlab::planner {

// A network of the study: maps a noisy trajectory x [batch, horizon, state_dim] and a diffusion
// time t [batch] (a float: the continuous time in (0, 1], or the discrete step index as a
// float) to a tensor of x's shape (predicted noise or clean trajectory, by the diffusion
// config). Implementations are torch::nn modules. Several threads may run forward (and the
// backward of their own graphs) on one instance at once, as the trainer's data-parallel step
// does (TrainOptions::data_parallel); what an implementation keeps between calls is guarded.
// Changing the parameters or the mode (train/eval) is for one thread, with no call under way.
class DenoiserImpl : public torch::nn::Module {
 public:
  virtual torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& t) = 0;
  // Networks conditioned on an observation history (Diffusion Policy's encoder): the number of
  // states To it reads; 0 for the others.
  virtual int64_t condition_states() const { return 0; }
  // Networks whose condition also carries the plan's goal state, one row after the history
  // (Diffusion Policy on goal-conditioned tasks).
  virtual bool reads_goal() const { return false; }
  // Networks that read their neighbours' overlapping states (CompDiffuser): the overlap N; 0
  // for the others.
  virtual int64_t neighbour_overlap() const { return 0; }
  // forward with the network's condition (normalised): the history [batch, condition_states(),
  // state_dim], oldest first, then the goal when reads_goal(), or the neighbours' overlaps [batch,
  // 2·neighbour_overlap(), state_dim], the previous chunk's last N states then the next chunk's
  // first N. Networks without either ignore it.
  virtual torch::Tensor ConditionedForward(const torch::Tensor& x, const torch::Tensor& t,
                                           const torch::Tensor& condition) {
    return forward(x, t);
  }
  // The network's output for x at t with `condition` when it is defined, else without: what
  // training, sampling and the analyses call.
  torch::Tensor Predict(const torch::Tensor& x, const torch::Tensor& t,
                        const torch::Tensor& condition) {
    return condition.defined() ? ConditionedForward(x, t, condition) : forward(x, t);
  }
  // Receptive field along the horizon in states (1 + Σ 2(k−1) for Eq-Net), 0 when unbounded.
  virtual int64_t receptive_field() const { return 0; }
};

}  // namespace stitchlab::planner
