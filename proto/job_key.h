#pragma once

#include <string>
#include <vector>

#include "stitchlab/v1/job.pb.h"
#include "stitchlab/v1/sweep.pb.h"

namespace stitchlab {

// The identity of a job: a hash of its canonical spec and of its parents' ids, so the same work
// asked for twice (the same dataset in twelve trials) is one job. Attempts, priority and the
// trial it came from are not part of the identity. 16 hex characters (64 bits).
std::string JobKey(const v1::JobSpec& spec, std::vector<std::string> parent_ids);

// The job of each stage of a trial, in stage order: its id and its parents' ids. Requires a
// trial whose `depends_on` names only earlier stages (ValidateSweepSpec checks that).
struct StageJob {
  const v1::StageSpec* stage;
  std::string id;
  std::vector<std::string> parent_ids;
};
std::vector<StageJob> TrialJobs(const v1::TrialSpec& trial);

// Deterministic serialisation: equal messages give equal bytes within one build.
std::string CanonicalBytes(const google::protobuf::Message& message);

}  // namespace stitchlab
