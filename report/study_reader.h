#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "stitchlab/v1/service.pb.h"

namespace stitchlab::report {

// What a report reads of a coordinator's stored study: the CLI reads it over gRPC
// (client/cli_study_reader.h), the coordinator's dashboard from its own database
// (server/dashboard/). Implementations answer as the UserService methods of the same names do.
class StudyReader {
 public:
  virtual ~StudyReader() = default;
  virtual absl::StatusOr<v1::QueryResultsResponse> Results(const std::string& sweep_ref) = 0;
  virtual absl::StatusOr<v1::DescribeJobResponse> Describe(const std::string& job_id) = 0;
  // Every job of the sweep (ListJobs with no limit): a report reads them at once, not one
  // Describe per row.
  virtual absl::StatusOr<v1::ListJobsResponse> Jobs(const std::string& sweep_ref) = 0;
  virtual absl::StatusOr<v1::GetMetricsResponse> Metrics(const std::string& job_id,
                                                         const std::string& key) = 0;
  // A stored blob's bytes, verified against `digest`.
  virtual absl::StatusOr<std::string> Blob(const std::string& digest) = 0;
};

}  // namespace stitchlab::report
