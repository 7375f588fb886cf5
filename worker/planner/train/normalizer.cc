#include "worker/planner/train/normalizer.h"

#include "absl/strings/str_cat.h"

namespace stitchlab::planner {

Normalizer::Normalizer(torch::Tensor min, torch::Tensor max)
    : min_(std::move(min)), max_(std::move(max)) {
  centre_ = (max_ + min_) / 2;
  half_range_ = (max_ - min_) / 2;
  half_range_ = torch::where(half_range_ > 0, half_range_, torch::ones_like(half_range_));
}

Normalizer Normalizer::Identity(int64_t dim) {
  return Normalizer(torch::full({dim}, -1.0f), torch::full({dim}, 1.0f));
}

absl::StatusOr<Normalizer> Normalizer::Fit(const std::vector<torch::Tensor>& trajectories) {
  if (trajectories.empty()) {
    return absl::InvalidArgumentError("normalizer: no trajectories to fit on");
  }
  torch::Tensor min, max;
  for (size_t i = 0; i < trajectories.size(); ++i) {
    const torch::Tensor& trajectory = trajectories[i];
    if (trajectory.dim() != 2 || trajectory.size(0) < 1 ||
        (min.defined() && trajectory.size(1) != min.size(0))) {
      return absl::InvalidArgumentError(absl::StrCat(
          "normalizer: trajectory ", i, " must be [L >= 1, D] with the D of the first one"));
    }
    const torch::Tensor x = trajectory.to(torch::kFloat32);
    const torch::Tensor lo = std::get<0>(x.min(0));
    const torch::Tensor hi = std::get<0>(x.max(0));
    min = min.defined() ? torch::minimum(min, lo) : lo;
    max = max.defined() ? torch::maximum(max, hi) : hi;
  }
  if (!torch::isfinite(min).all().item<bool>() || !torch::isfinite(max).all().item<bool>()) {
    return absl::InvalidArgumentError("normalizer: trajectories hold non-finite states");
  }
  return Normalizer(min.contiguous(), max.contiguous());
}

absl::StatusOr<Normalizer> Normalizer::FromBounds(const torch::Tensor& min,
                                                  const torch::Tensor& max) {
  if (!min.defined() || !max.defined() || min.dim() != 1 || max.sizes() != min.sizes() ||
      min.size(0) < 1) {
    return absl::InvalidArgumentError("normalizer: bounds must be two [D] tensors, D >= 1");
  }
  const torch::Tensor lo = min.to(torch::kFloat32).contiguous();
  const torch::Tensor hi = max.to(torch::kFloat32).contiguous();
  if (!(hi >= lo).all().item<bool>()) {
    return absl::InvalidArgumentError("normalizer: max < min in some dimension");
  }
  return Normalizer(lo, hi);
}

torch::Tensor Normalizer::Normalize(const torch::Tensor& x) const {
  return (x - centre_) / half_range_;
}

torch::Tensor Normalizer::Unnormalize(const torch::Tensor& y) const {
  return y * half_range_ + centre_;
}

}  // namespace stitchlab::planner
