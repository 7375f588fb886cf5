#pragma once

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"

namespace stitchlab::metrics {

// The mean of per-seed values and the half-width of its two-sided 95% confidence interval:
// the interval is [mean - half_width, mean + half_width]. A plain value type.
struct MeanInterval {
  double mean = 0.0;
  double half_width = 0.0;
  // Number of values (seeds) behind the estimate.
  int64_t n = 0;
};

// The 0.975 quantile of Student's t with `degrees_of_freedom` degrees of freedom, from a table
// for 1..30 and 1.96 (the normal quantile) above 30. Requires degrees_of_freedom >= 1.
double StudentT975(int64_t degrees_of_freedom);

// Mean of `values` and half-width t(0.975, n - 1) * s / sqrt(n), with s the sample standard
// deviation (n - 1 in the denominator). One value gives half-width 0. Fails with
// InvalidArgument on an empty input or a non-finite value (naming its index).
absl::StatusOr<MeanInterval> MeanWithConfidence95(const std::vector<double>& values);

}  // namespace stitchlab::metrics
