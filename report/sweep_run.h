#pragma once

#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "metrics/confidence.h"
#include "report/study_reader.h"
#include "stitchlab/v1/job.pb.h"

namespace stitchlab::report {

// One job of a trial, as the report needs it.
struct StageRun {
  std::string stage;
  std::string job_id;
  v1::JobState state = v1::JOB_STATE_UNSPECIFIED;
  std::map<std::string, double> values;
  std::map<std::string, std::string> outputs;  // name → digest
  v1::JobSpec spec;
};

struct TrialRun {
  int index = 0;
  std::map<std::string, std::string> params;
  std::map<v1::JobKind, StageRun> stages;  // the first stage of each kind
  const StageRun* Find(v1::JobKind kind) const;
};

// Trials that differ only in their seeds: one model configuration of the sweep.
struct TrialGroup {
  std::string label;                          // e.g. "eqnet" or "eqnet, count=100"
  std::map<std::string, std::string> params;  // the group's non-seed parameters
  std::vector<TrialRun> trials;
  // The mean and 95 % interval over the group's trials of a job kind's result value; n = 0
  // when no trial has it.
  metrics::MeanInterval Value(v1::JobKind kind, const std::string& key) const;
};

struct SweepRun {
  std::string name;
  std::vector<TrialGroup> groups;  // in trial order of their first trial
  int trials = 0;
  int unfinished_jobs = 0;  // not succeeded (failed, cancelled, still running)
};

// Whether a sweep parameter is a seed (its last path component is "seed"): seeds are what
// groups average over.
bool IsSeedParameter(const std::string& key);

// Whether a sweep parameter only schedules its stage ("train.priority", "sample.max_attempts"):
// it changes when a job runs, not what it computes, so it neither forms groups nor labels them.
bool IsSchedulingParameter(const std::string& key);

// Groups whose labels collide (two Eq-Nets that differ only inside their model map) get the
// leaves that tell them apart appended: "eqnet" and "eqnet, fourier_features=8". Values that
// are flow maps are compared leaf by leaf; a leaf absent from a group is left out of its label.
void DistinguishGroupLabels(std::vector<TrialGroup>& groups);
// The same for labels of parameter sets (labels[i] of params[i]), e.g. a figure's series whose
// groups differ only in their model maps once the x-axis parameter is left out.
void DistinguishLabels(std::vector<std::string>& labels,
                       const std::vector<std::map<std::string, std::string>>& params);

// A short label for a set of parameters: an architecture inside a model map stands for the
// map ("{architecture: eqnet, eqnet: {...}}" → "eqnet"), other values read "leaf=value";
// `skip` names keys to leave out. "default" when nothing is left.
std::string GroupLabel(const std::map<std::string, std::string>& params,
                       const std::vector<std::string>& skip = {});

// Reads a sweep's results and jobs and groups its trials.
absl::StatusOr<SweepRun> LoadSweepRun(StudyReader& reader, const std::string& sweep);
// Groups a sweep's trials from result rows already read (QueryResults' rows) and its jobs.
absl::StatusOr<SweepRun> GroupSweepRun(const std::string& sweep,
                                       const std::vector<v1::ResultRow>& rows,
                                       const v1::ListJobsResponse& jobs);

// A job's metric series `key` as (step, value) pairs in step order.
absl::StatusOr<std::vector<std::pair<int64_t, double>>> LoadSeries(StudyReader& reader,
                                                                   const std::string& job_id,
                                                                   const std::string& key);

}  // namespace stitchlab::report
