#pragma once

#include "worker/runner.h"

namespace stitchlab::worker {

// The `collect` job: records a task's scripted demonstrations as a stitchlab.v1.Dataset blob
// (output "dataset"). Maze runs `count` corner-to-corner demonstrations; Maze-GC records its
// released walk set (border-to-corner walks plus `count` mirrored corner walks). Result values:
// trajectories, success_rate, distinct_paths, and for Maze-GC evaluation_pairs. Other tasks are
// UNIMPLEMENTED (not retried) until the task suite has them.
class CollectRunner final : public Runner {
 public:
  absl::StatusOr<JobOutcome> Run(JobContext& context) override;
};

}  // namespace stitchlab::worker
