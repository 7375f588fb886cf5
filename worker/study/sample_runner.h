#pragma once

#include "worker/runner.h"

namespace stitchlab::worker {

// The `sample` job: draws sample.count plans from the parent train job's "checkpoint" (EMA
// weights), inpainting the known start (and, for goal-conditioned tasks, the start and goal of
// each evaluation pair in turn), up-samples them to full rate, executes them in the task and
// scores the rollouts against the training "dataset" (docs/spec.md §2). Outputs "samples" (a
// stitchlab.v1.SampleSet) and "rollouts_png" (the first 30 rollouts drawn on the maze). Metric
// series "memorization": unique novel-and-complete outcomes vs samples drawn. Result values:
// samples, success_rate, completion_rate, novelty_rate, novel_and_complete_rate,
// unique_novel_and_complete, unique_outcomes, unique_successful_outcomes,
// unique_successful_novel_by_equality, evaluation_pairs (goal tasks), plans_per_second.
class SampleRunner final : public Runner {
 public:
  absl::StatusOr<JobOutcome> Run(JobContext& context) override;
};

}  // namespace stitchlab::worker
