#pragma once

#include <atomic>
#include <string>

#include "absl/status/status.h"
#include "stitchlab/v1/sweep.pb.h"
#include "worker/runner.h"

namespace stitchlab::worker {

struct LocalRunOptions {
  std::string out_dir;
  int trial = 0;           // which trial of the sweep file to run.
  std::string only_stage;  // run this stage (and what it needs); empty: every stage.
  int threads = 2;
  const std::atomic<bool>* stop = nullptr;  // set by a signal handler: checkpoint and return.
};

// `stitchlab-worker run`: runs one trial of a sweep file in this process, with the same runners
// as a leased job, without a coordinator. Everything lands under out_dir:
//   blobs/<sha256>            every blob (datasets, checkpoints, samples, figures)
//   jobs/<job id>.outputs     a finished job's outputs (name digest per line): a rerun reuses it
//   jobs/<job id>.checkpoint  the newest periodic checkpoint's digest: a rerun resumes from it
//   <stage>/result.json       the job's result values
//   <stage>/metrics.csv       key,step,value
//   <stage>/<output>.png|.pb  a copy of each output blob
// Job ids are the coordinator's (JobKey), so the same stage in another file is found again.
absl::Status RunTrialLocally(const v1::SweepSpec& sweep, const RunnerRegistry& registry,
                             const LocalRunOptions& options);

}  // namespace stitchlab::worker
