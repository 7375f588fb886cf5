#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "stitchlab/v1/service.pb.h"
#include "storage/database.h"

namespace stitchlab::server {

// Read-only queries behind the user service: sweeps and their progress, jobs, metric series,
// results and workers. Each call reads one consistent snapshot. Thread-safe.
class Catalog {
 public:
  // `db` must outlive the catalog.
  explicit Catalog(storage::Database* db) : db_(db) {}

  absl::StatusOr<v1::ListSweepsResponse> ListSweeps(int limit);
  absl::StatusOr<v1::SweepStatus> Status(const std::string& sweep_ref);
  // The sweep as submitted; its trials only if `trials`.
  absl::StatusOr<v1::SweepSpec> Spec(const std::string& sweep_ref, bool trials);
  absl::StatusOr<v1::ListJobsResponse> ListJobs(const v1::ListJobsRequest& request);
  absl::StatusOr<v1::DescribeJobResponse> Describe(const std::string& job_id);
  absl::StatusOr<v1::GetMetricsResponse> Metrics(const std::string& job_id, const std::string& key);
  // One row per stage of every trial whose job has a result (or has failed).
  absl::StatusOr<v1::QueryResultsResponse> Results(const std::string& sweep_ref);
  absl::StatusOr<v1::ListWorkersResponse> Workers();

 private:
  storage::Database* db_;
};

}  // namespace stitchlab::server
