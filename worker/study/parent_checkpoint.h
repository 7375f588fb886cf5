#pragma once

#include <cstdint>

#include "absl/status/statusor.h"
#include "worker/runner.h"
#include "worker/study/planner_config.h"

namespace stitchlab::worker {

// The weights a sample or analyze job runs: its parent train job's final "checkpoint", or with
// checkpoint_step > 0 the snapshot "checkpoint@STEP" (TrainConfig.snapshot_every), which must hold
// exactly that many optimiser steps. FailedPreconditionError naming checkpoint_step when the
// parent published no such snapshot.
absl::StatusOr<TrainedModel> FetchParentModel(JobContext& context, int64_t checkpoint_step);

}  // namespace stitchlab::worker
