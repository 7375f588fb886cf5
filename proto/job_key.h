#pragma once

#include <string>
#include <vector>

#include "stitchlab/v1/job.pb.h"

namespace stitchlab {

// The identity of a job: a hash of its canonical spec and of its parents' ids, so the same work
// asked for twice (the same dataset in twelve trials) is one job. Attempts, priority and the
// trial it came from are not part of the identity. 16 hex characters (64 bits).
std::string JobKey(const v1::JobSpec& spec, std::vector<std::string> parent_ids);

// Deterministic serialisation: equal messages give equal bytes within one build.
std::string CanonicalBytes(const google::protobuf::Message& message);

}  // namespace stitchlab
