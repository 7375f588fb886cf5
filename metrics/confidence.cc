#include "metrics/confidence.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace stitchlab::metrics {
namespace {

// t(0.975, dof) for dof = 1..30; kT975[dof - 1].
constexpr double kT975[] = {
    12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
    2.2010,  2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
    2.0796,  2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423,
};
constexpr int64_t kTableSize = sizeof(kT975) / sizeof(kT975[0]);
constexpr double kNormal975 = 1.96;

}  // namespace

double StudentT975(int64_t degrees_of_freedom) {
  if (degrees_of_freedom < 1) {
    std::fprintf(stderr, "stitchlab: StudentT975 needs >= 1 degree of freedom, got %lld\n",
                 static_cast<long long>(degrees_of_freedom));
    std::abort();
  }
  return degrees_of_freedom <= kTableSize ? kT975[degrees_of_freedom - 1] : kNormal975;
}

absl::StatusOr<MeanInterval> MeanWithConfidence95(const std::vector<double>& values) {
  if (values.empty()) {
    return absl::InvalidArgumentError("a confidence interval needs at least one value");
  }
  double sum = 0.0;
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      return absl::InvalidArgumentError(absl::StrCat("value ", i, " is not finite: ", values[i]));
    }
    sum += values[i];
  }
  MeanInterval result;
  result.n = static_cast<int64_t>(values.size());
  result.mean = sum / static_cast<double>(result.n);
  if (result.n == 1) return result;
  double squares = 0.0;
  for (double v : values) squares += (v - result.mean) * (v - result.mean);
  const double sd = std::sqrt(squares / static_cast<double>(result.n - 1));
  result.half_width = StudentT975(result.n - 1) * sd / std::sqrt(static_cast<double>(result.n));
  return result;
}

}  // namespace stitchlab::metrics
