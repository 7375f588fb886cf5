#pragma once

#include "worker/runner.h"

namespace stitchlab::worker {

// The synthetic `probe` job for service tests and load benchmarks: runs `steps` steps over
// `sleep_seconds`, saving a checkpoint after each (a retry resumes after the last one), writes a
// metric per step and an output blob ("probe") of `blob_bytes` seeded bytes, and can be told to
// fail (retryably for its first `fail_attempts` attempts, or for good) or to hang. Its result:
// value (from the seed), steps_run (this attempt), resumed_from (first step of this attempt).
class ProbeRunner final : public Runner {
 public:
  absl::StatusOr<JobOutcome> Run(JobContext& context) override;
};

}  // namespace stitchlab::worker
