#pragma once

// Expansion of a SweepPlan into the trials of a v1::SweepSpec: each grid point in order, `count`
// trials at each, every trial applying its axis values, fixed values and random draws to a clone
// of each stage's body and converting it into the stage's JobSpec. Owns the checks of the stage
// fields and of the pipeline (proto/spec_validator.h), whose errors it maps back to the line of
// the file that set the offending field. See sweep/sweep_plan.h for how the parser's parts fit
// together.

#include <string>

#include "absl/status/status.h"
#include "stitchlab/v1/sweep.pb.h"
#include "sweep/sweep_plan.h"

namespace stitchlab {
namespace sweep_internal {

// Appends the trials of `plan` to `spec`, drawing random values from a generator seeded with
// plan.seed. Errors name `origin` as SweepError does, with " (trial N)" when there are several.
absl::Status ExpandTrials(const std::string& origin, const SweepPlan& plan, v1::SweepSpec* spec);

// Validates the expanded `spec` as a whole (ValidateSweepSpec), reporting an error at the line of
// the stage field it names.
absl::Status CheckPipeline(const std::string& origin, const SweepPlan& plan,
                           const v1::SweepSpec& spec);

}  // namespace sweep_internal
}  // namespace stitchlab
