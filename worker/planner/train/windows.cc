#include "worker/planner/train/windows.h"

#include <algorithm>

#include "absl/strings/str_cat.h"

namespace stitchlab::planner {

absl::StatusOr<WindowDataset> WindowDataset::Create(const std::vector<torch::Tensor>& trajectories,
                                                    int64_t horizon, int64_t skip) {
  if (horizon < 1) {
    return absl::InvalidArgumentError(absl::StrCat("train.horizon must be >= 1, got ", horizon));
  }
  if (skip < 1) {
    return absl::InvalidArgumentError(absl::StrCat("train.skip must be >= 1, got ", skip));
  }
  if (trajectories.empty()) return absl::InvalidArgumentError("windows: the dataset is empty");
  WindowDataset data;
  data.horizon_ = horizon;
  data.skip_ = skip;
  const int64_t span = data.span();
  const int64_t dim = trajectories[0].dim() == 2 ? trajectories[0].size(1) : 0;
  std::vector<torch::Tensor> parts;
  std::vector<int64_t> starts, lasts, firsts;
  int64_t offset = 0;
  for (size_t i = 0; i < trajectories.size(); ++i) {
    const torch::Tensor& trajectory = trajectories[i];
    if (trajectory.dim() != 2 || trajectory.size(0) < 1 || trajectory.size(1) != dim || dim < 1) {
      return absl::InvalidArgumentError(absl::StrCat(
          "windows: trajectory ", i, " must be [L >= 1, D >= 1] with the D of the first one"));
    }
    const int64_t length = trajectory.size(0);
    const int64_t windows = std::max<int64_t>(1, length - span + 1);
    firsts.push_back(static_cast<int64_t>(starts.size()));
    for (int64_t s = 0; s < windows; ++s) {
      starts.push_back(offset + s);
      lasts.push_back(offset + length - 1);
    }
    parts.push_back(trajectory.to(torch::kFloat32));
    offset += length;
  }
  data.states_ = torch::cat(parts, 0).contiguous();
  data.window_start_ = torch::tensor(starts, torch::kLong);
  data.window_last_ = torch::tensor(lasts, torch::kLong);
  data.first_window_ = torch::tensor(firsts, torch::kLong);
  return data;
}

torch::Tensor WindowDataset::Gather(const torch::Tensor& indices) const {
  const torch::Tensor offsets = torch::arange(horizon_, torch::kLong) * skip_;
  const torch::Tensor rows =
      torch::minimum(window_start_.index_select(0, indices).unsqueeze(1) + offsets.unsqueeze(0),
                     window_last_.index_select(0, indices).unsqueeze(1));
  return states_.index_select(0, rows.reshape({-1})).view({indices.size(0), horizon_, -1});
}

torch::Tensor WindowDataset::Window(int64_t index) const {
  return Gather(torch::tensor({index}, torch::kLong))[0];
}

torch::Tensor WindowDataset::Sample(int64_t batch, torch::Generator& generator) const {
  return Gather(torch::randint(size(), {batch}, generator, torch::kLong));
}

torch::Tensor WindowDataset::Sample(int64_t batch, double starts,
                                    torch::Generator& generator) const {
  return Gather(Draw(batch, starts, generator));
}

torch::Tensor WindowDataset::Draw(int64_t batch, double starts, torch::Generator& generator) const {
  torch::Tensor indices = torch::randint(size(), {batch}, generator, torch::kLong);
  if (!(starts > 0)) return indices;
  const torch::Tensor replace = torch::rand({batch}, generator) < starts;
  const torch::Tensor first = first_window_.index_select(
      0, torch::randint(first_window_.size(0), {batch}, generator, torch::kLong));
  return torch::where(replace, first, indices);
}

torch::Tensor WindowDataset::Goals(const torch::Tensor& indices) const {
  return states_.index_select(0, window_last_.index_select(0, indices));
}

torch::Tensor SkipWindow(const torch::Tensor& trajectory, int64_t start, int64_t horizon,
                         int64_t skip) {
  const torch::Tensor rows =
      (torch::arange(horizon, torch::kLong) * skip + start).clamp_max(trajectory.size(0) - 1);
  return trajectory.index_select(0, rows);
}

torch::Tensor Upsample(const torch::Tensor& plans, int64_t skip, int64_t length) {
  const int64_t horizon = plans.size(-2);
  if (length <= 0) length = (horizon - 1) * skip + 1;
  const torch::Tensor position = torch::arange(length, torch::kLong);
  const torch::Tensor low = torch::div(position, skip, "floor").clamp_max(horizon - 1);
  const torch::Tensor high = (low + 1).clamp_max(horizon - 1);
  // Weight r/skip of the upper neighbour; 0 past the last plan state.
  torch::Tensor weight =
      (position - low * skip).to(plans.scalar_type()) / static_cast<double>(skip);
  weight = torch::where(low == high, torch::zeros_like(weight), weight).unsqueeze(1);
  const torch::Tensor lower = plans.index_select(-2, low);
  const torch::Tensor upper = plans.index_select(-2, high);
  return lower + weight * (upper - lower);
}

torch::Tensor Shift(const torch::Tensor& windows, const torch::Tensor& shifts) {
  const int64_t batch = windows.size(0), horizon = windows.size(1), dim = windows.size(2);
  const torch::Tensor rows =
      (torch::arange(horizon, torch::kLong).unsqueeze(0) + shifts.unsqueeze(1))
          .clamp_max(horizon - 1);
  return windows.gather(1, rows.unsqueeze(2).expand({batch, horizon, dim}));
}

torch::Tensor ShiftAugment(const torch::Tensor& windows, torch::Generator& generator) {
  const int64_t horizon = windows.size(1);
  return Shift(windows, torch::randint(1, horizon + 1, {windows.size(0)}, generator, torch::kLong));
}

}  // namespace stitchlab::planner
