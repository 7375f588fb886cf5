#pragma once

// The `parameters`, `zip` and `random` sections of a sweep file: parsing them into a SweepPlan's
// grid axes (sorted into file order), fixed values, distribution parameters (draws), seed and
// count, and checking that the grid stays within kMaxTrialsPerSweep. Owns the "<stage>.<field
// path>" keys (each must name a field of its stage's config, and be set once). The values
// themselves are converted, and checked, when a trial is built (sweep/sweep_expand.cc). See
// sweep/sweep_plan.h for how the parser's parts fit together.

#include <string>

#include "absl/status/status.h"
#include "sweep/sweep_plan.h"

namespace stitchlab {
namespace sweep_internal {

// Parses the three sections, each nullptr when the file lacks it, into `plan`, whose stages are
// already parsed. Errors name `origin` as SweepError does.
absl::Status ParseSweepParams(const std::string& origin, const Section* parameters,
                              const Section* zip, const Section* random, SweepPlan* plan);

}  // namespace sweep_internal
}  // namespace stitchlab
