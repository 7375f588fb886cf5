#pragma once

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "worker/planner/torch.h"

namespace stitchlab::planner {

// Per-state-dimension min-max normalisation to [-1, 1] (docs/spec.md §1: "observations are min-max
// normalised to [-1, 1] for all models"), fitted on a dataset and stored with the model.
// y = (x − centre) / half_range with centre = (max + min)/2, half_range = (max − min)/2; a
// dimension with max == min gets half_range 1 (maps the constant to 0), so the map is always
// invertible. Tensors are float32 of shape [..., D]. Immutable; thread-safe.
class Normalizer {
 public:
  // The identity on `dim` dimensions (the released runs' "no normalisation"): bounds [-1, 1].
  static Normalizer Identity(int64_t dim);
  // Fits on every state of the trajectories (each [L_i, D], L_i ≥ 1, same D).
  static absl::StatusOr<Normalizer> Fit(const std::vector<torch::Tensor>& trajectories);
  // From stored bounds (float32 [D] each, max ≥ min elementwise).
  static absl::StatusOr<Normalizer> FromBounds(const torch::Tensor& min, const torch::Tensor& max);

  Normalizer() = default;  // Empty (dim() == 0); assign one of the above before use.

  int64_t dim() const { return min_.defined() ? min_.size(0) : 0; }
  const torch::Tensor& min() const { return min_; }
  const torch::Tensor& max() const { return max_; }

  torch::Tensor Normalize(const torch::Tensor& x) const;
  torch::Tensor Unnormalize(const torch::Tensor& y) const;

 private:
  Normalizer(torch::Tensor min, torch::Tensor max);

  torch::Tensor min_, max_, centre_, half_range_;
};

}  // namespace stitchlab::planner
