#pragma once

// Sweep files: a YAML description of a grid / random search over the stages of a pipeline, in the
// shape of W&B sweeps and Hydra multirun. docs/sweep-files.md describes the format.

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "stitchlab/v1/sweep.pb.h"
#include "sweep/sweep_overrides.h"

namespace stitchlab {

// Parses and expands a sweep file into one TrialSpec per grid point and random draw. Errors are
// absl::InvalidArgumentError reading "FILE:LINE:COL: FIELD: what is wrong" (LINE and COL 1-based),
// e.g. "demo.yaml:12:14: train.model.eqnet.depth: must be in [0, 1000], got -3"; an unreadable
// file is absl::NotFoundError.
// `overrides` are applied to the file before it is read (sweep/sweep_overrides.h) and recorded in
// the spec; the spec's source stays the file's text.
absl::StatusOr<v1::SweepSpec> ParseSweepFile(const std::string& path,
                                             const std::vector<SweepOverride>& overrides = {});

// As ParseSweepFile, for text read elsewhere; `origin` names it in errors and in source_path.
absl::StatusOr<v1::SweepSpec> ParseSweepText(const std::string& text, const std::string& origin,
                                             const std::vector<SweepOverride>& overrides = {});

// A human-readable listing of the expanded trials, one block per trial: its index and params,
// then its stages with their kinds, dependencies and job ids, and last the distinct jobs (for
// `stitchlab sweep validate`).
std::string DescribeTrials(const v1::SweepSpec& spec);

// "N distinct jobs: A collect, B train, ..." over all trials of all `specs`: the work they ask
// for once identical stages are one job (proto/job_key.h), kinds in order of first appearance.
std::string DescribeDistinctJobs(const std::vector<v1::SweepSpec>& specs);

}  // namespace stitchlab
