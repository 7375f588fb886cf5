#pragma once

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {

// The training windows of a dataset of trajectories at a down-sampled horizon ("skip
// planning", docs/spec.md §1): a window starting at state s holds states s, s + skip, …,
// s + (horizon − 1)·skip, i.e. it spans (horizon − 1)·skip + 1 full-rate states. A trajectory
// of length L ≥ span gives the L − span + 1 windows that lie inside it; a shorter one gives one
// window from its start, padded with its last state (e.g. the released 500-step mazes at
// horizon 512). Holds one float32 copy of the states; immutable, thread-safe (random draws use
// the caller's generator).
class WindowDataset {
 public:
  // Trajectories [L_i ≥ 1, D] with one D; horizon ≥ 1; skip ≥ 1.
  static absl::StatusOr<WindowDataset> Create(const std::vector<torch::Tensor>& trajectories,
                                              int64_t horizon, int64_t skip);

  int64_t size() const { return window_start_.size(0); }
  int64_t horizon() const { return horizon_; }
  int64_t skip() const { return skip_; }
  int64_t span() const { return (horizon_ - 1) * skip_ + 1; }
  int64_t state_dim() const { return states_.size(1); }

  // Windows [B, horizon, D] for window indices [B] (int64, each in [0, size())).
  torch::Tensor Gather(const torch::Tensor& indices) const;
  torch::Tensor Window(int64_t index) const;  // [horizon, D]
  // `batch` windows drawn uniformly with replacement.
  torch::Tensor Sample(int64_t batch, torch::Generator& generator) const;
  // The same, then each draw replaced with probability `starts` by the first window of a
  // trajectory drawn uniformly (the windows that begin where a demonstration begins). starts 0:
  // Sample's draws exactly.
  torch::Tensor Sample(int64_t batch, double starts, torch::Generator& generator) const;
  // The window indices [batch] that Sample(batch, starts, generator) gathers, drawn the same way.
  torch::Tensor Draw(int64_t batch, double starts, torch::Generator& generator) const;
  // The last state of each window's trajectory (its goal, for goal-conditioned tasks) for window
  // indices [B]: [B, D].
  torch::Tensor Goals(const torch::Tensor& indices) const;

 private:
  WindowDataset() = default;

  int64_t horizon_ = 0, skip_ = 1;
  torch::Tensor states_;        // [Σ L_i, D], trajectories back to back.
  torch::Tensor window_start_;  // [N] int64: row of a window's first state in states_.
  torch::Tensor window_last_;   // [N] int64: row of its trajectory's last state.
  torch::Tensor first_window_;  // [trajectories] int64: index of each one's first window.
};

// States start, start + skip, … of `trajectory` [L, D] for `horizon` states, repeating the last
// state past the end: [horizon, D].
torch::Tensor SkipWindow(const torch::Tensor& trajectory, int64_t start, int64_t horizon,
                         int64_t skip);

// Linear interpolation of plans [..., H, D] taken every `skip` states back to full rate:
// [..., length, D] with out[j·skip + r] = p[j] + (r/skip)(p[j+1] − p[j]). length ≤ 0 means
// (H − 1)·skip + 1; a longer length repeats the last state, a shorter one truncates.
torch::Tensor Upsample(const torch::Tensor& plans, int64_t skip, int64_t length = 0);

// Shift augmentation (docs/spec.md §3, paper §3.3) of windows [B, H, D] by per-window shifts [B]
// (int64): out[b, j] = x[b, min(j + shift_b, H − 1)], dropping the first shift_b states and
// padding the end with the last state.
torch::Tensor Shift(const torch::Tensor& windows, const torch::Tensor& shifts);
// Shift with shift_b ~ U{1, …, H} drawn from `generator` (the paper's i ~ U[1, T]).
torch::Tensor ShiftAugment(const torch::Tensor& windows, torch::Generator& generator);

}  // namespace stitchlab::planner
