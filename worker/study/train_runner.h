#pragma once

#include "worker/runner.h"

namespace stitchlab::worker {

// The `train` job: trains the TrainSpec's network on the parent collect job's "dataset"
// (docs/spec.md §4), saving a periodic checkpoint every train.checkpoint_every steps; a retry
// resumes from the newest one and continues exactly as if uninterrupted. Outputs "checkpoint" (the
// final one: model, EMA, optimiser, normaliser, config) and passes "dataset" on for the sample
// job's novelty scoring. Metric series "loss" (block means, at most ~2,000 points) and
// "learning_rate". Result values: final_loss (mean of the last 100 steps), steps, steps_per_second,
// parameters, receptive_field (states; 0 = unbounded), wall_seconds.
class TrainRunner final : public Runner {
 public:
  absl::StatusOr<JobOutcome> Run(JobContext& context) override;
};

}  // namespace stitchlab::worker
