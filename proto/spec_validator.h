#pragma once

#include <optional>
#include <string>

#include "absl/status/status.h"
#include "stitchlab/v1/job.pb.h"
#include "stitchlab/v1/sweep.pb.h"

namespace stitchlab {

// A problem with one field. `field` is a dotted path relative to the stage body of a sweep file,
// which is the kind's config message: CollectConfig, TrainSpec, SampleConfig, AnalysisConfig or
// ProbeConfig (e.g. "task.maze.size", "model.eqnet.channels").
struct FieldError {
  std::string field;
  std::string message;
};

// The first out-of-range or missing field of `spec`, or nullopt when the spec is valid.
std::optional<FieldError> ValidateJobSpec(const v1::JobSpec& spec);

// The job kind a spec describes (UNSPECIFIED when no oneof member is set).
v1::JobKind KindOf(const v1::JobSpec& spec);

// Validates every stage of every trial and each trial's pipeline (unique stage names, parents
// named before their children, a train stage fed by a collect stage, sample and analyze stages
// fed by a train stage whose snapshots include their checkpoint_step). Errors read "trial 3,
// stage train: model.eqnet.depth: must be ...".
absl::Status ValidateSweepSpec(const v1::SweepSpec& sweep);

// Whether a train job with config `train` publishes the snapshot "checkpoint@STEP" of `step`:
// a positive multiple of snapshot_every below steps, or steps itself, when snapshot_every > 0.
bool IsSnapshotStep(const v1::TrainConfig& train, int64_t step);
// The name of the output that holds a train job's snapshot at `step`.
std::string SnapshotOutput(int64_t step);

// Limits that keep one request from exhausting the coordinator.
inline constexpr int kMaxTrialsPerSweep = 100'000;
inline constexpr int kMaxStagesPerTrial = 64;

}  // namespace stitchlab
