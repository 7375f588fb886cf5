#include "proto/job_key.h"

#include <algorithm>
#include <map>

#include "common/sha256.h"
#include "google/protobuf/io/coded_stream.h"
#include "google/protobuf/io/zero_copy_stream_impl_lite.h"

namespace stitchlab {

std::string CanonicalBytes(const google::protobuf::Message& message) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream raw(&bytes);
    google::protobuf::io::CodedOutputStream coded(&raw);
    coded.SetSerializationDeterministic(true);
    message.SerializeToCodedStream(&coded);
  }
  return bytes;
}

std::string JobKey(const v1::JobSpec& spec, std::vector<std::string> parent_ids) {
  std::sort(parent_ids.begin(), parent_ids.end());
  Sha256 sha;
  sha.Update("stitchlab.job.v1\n");
  sha.Update(CanonicalBytes(spec));
  for (const std::string& parent : parent_ids) {
    sha.Update("\nparent ");
    sha.Update(parent);
  }
  return sha.FinishHex().substr(0, 16);
}

std::vector<StageJob> TrialJobs(const v1::TrialSpec& trial) {
  std::vector<StageJob> jobs;
  std::map<std::string, std::string> by_stage;
  for (const v1::StageSpec& stage : trial.stages()) {
    StageJob job{&stage, "", {}};
    for (const std::string& dep : stage.depends_on()) {
      const std::string& parent = by_stage.at(dep);
      if (std::find(job.parent_ids.begin(), job.parent_ids.end(), parent) == job.parent_ids.end()) {
        job.parent_ids.push_back(parent);
      }
    }
    job.id = JobKey(stage.spec(), job.parent_ids);
    by_stage[stage.name()] = job.id;
    jobs.push_back(std::move(job));
  }
  return jobs;
}

}  // namespace stitchlab
