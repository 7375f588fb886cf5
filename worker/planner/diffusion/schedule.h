#pragma once

#include <cstdint>

#include "worker/planner/torch.h"

namespace stitchlab::planner {

// Noise schedules of the variance-preserving (VP) process x_t = α_t x_0 + σ_t ε with
// σ_t = sqrt(1 − α_t²) (docs/spec.md §4; CleanDiffuser's `cosine_noise_schedule` and
// `linear_noise_schedule`). Free functions of a time t in [0, 1]; no state, thread-safe.
enum class Schedule {
  // α_t = cos(π/2 · (t' + s)/(1 + s)) / cos(π/2 · s/(1 + s)), s = 0.008, t' = min(t, 0.9946):
  // the clip keeps σ_t < 1 and the log-SNR finite at the end of the process.
  kCosine,
  // Linear VP-SDE β(t) = β0 + (β1 − β0) t, β0 = 0.1, β1 = 20:
  // α_t = exp(−(β0 t + (β1 − β0) t²/2) / 2).
  kLinear,
};

// How the network sees diffusion time (docs/spec.md §4).
enum class TimeForm {
  // t ~ U[kMinTime, MaxTime(schedule)]; the network sees the float t; any number of sampling
  // steps.
  kContinuous,
  // T steps on the grid t_k = linspace(kMinTime, 1, T), k = 0 … T−1; the network sees k as a
  // float; sampling visits at most T grid points.
  kDiscrete,
};

inline constexpr double kMinTime = 1e-3;        // CleanDiffuser's `epsilon`.
inline constexpr double kCosineOffset = 0.008;  // s of the cosine schedule.
inline constexpr double kCosineMaxTime = 0.9946;
inline constexpr double kLinearBeta0 = 0.1;
inline constexpr double kLinearBeta1 = 20.0;

// The largest time of the process: 0.9946 for the cosine schedule, 1 for the linear one.
double MaxTime(Schedule schedule);

// α_t at a time t in [0, 1] (α_0 = 1), in double precision.
double Alpha(Schedule schedule, double t);
// σ_t = sqrt(1 − α_t²).
double Sigma(Schedule schedule, double t);

// Elementwise α_t of a float64 or float32 tensor of times (any shape); same dtype as `t`.
torch::Tensor Alpha(Schedule schedule, const torch::Tensor& t);

// Time of grid point k of the discrete form with T steps: linspace(kMinTime, 1, T)[k]
// (T == 1 gives kMinTime). Precondition: 0 ≤ k < T.
double DiscreteTime(int64_t k, int64_t train_steps);

}  // namespace stitchlab::planner
