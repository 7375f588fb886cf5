#include "worker/planner/diffusion/schedule.h"

#include <algorithm>
#include <cmath>

namespace stitchlab::planner {
namespace {

constexpr double kHalfPi = 1.5707963267948966;

}  // namespace

double MaxTime(Schedule schedule) { return schedule == Schedule::kCosine ? kCosineMaxTime : 1.0; }

double Alpha(Schedule schedule, double t) {
  if (schedule == Schedule::kCosine) {
    const double clipped = std::min(t, kCosineMaxTime);
    return std::cos(kHalfPi * (clipped + kCosineOffset) / (1.0 + kCosineOffset)) /
           std::cos(kHalfPi * kCosineOffset / (1.0 + kCosineOffset));
  }
  return std::exp(-(kLinearBeta0 * t + (kLinearBeta1 - kLinearBeta0) * t * t / 2.0) / 2.0);
}

double Sigma(Schedule schedule, double t) {
  const double alpha = Alpha(schedule, t);
  return std::sqrt(std::max(0.0, 1.0 - alpha * alpha));
}

torch::Tensor Alpha(Schedule schedule, const torch::Tensor& t) {
  const torch::Tensor time = t.to(torch::kFloat64);
  torch::Tensor alpha;
  if (schedule == Schedule::kCosine) {
    const torch::Tensor clipped = time.clamp_max(kCosineMaxTime);
    alpha = torch::cos(kHalfPi * (clipped + kCosineOffset) / (1.0 + kCosineOffset)) /
            std::cos(kHalfPi * kCosineOffset / (1.0 + kCosineOffset));
  } else {
    alpha = torch::exp(-(kLinearBeta0 * time + (kLinearBeta1 - kLinearBeta0) * time * time / 2.0) /
                       2.0);
  }
  return alpha.to(t.scalar_type());
}

double DiscreteTime(int64_t k, int64_t train_steps) {
  if (train_steps <= 1) return kMinTime;
  return kMinTime +
         (1.0 - kMinTime) * static_cast<double>(k) / static_cast<double>(train_steps - 1);
}

}  // namespace stitchlab::planner
