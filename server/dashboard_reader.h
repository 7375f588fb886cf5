#pragma once

#include <string>

#include "report/study_reader.h"
#include "server/catalog.h"
#include "storage/database.h"

namespace stitchlab::server {

// The report's reads answered from the coordinator's own database, as the UserService would
// answer them: the dashboard draws the report's figures with it. Thread-safe.
class CatalogStudyReader : public report::StudyReader {
 public:
  // Both must outlive the reader.
  CatalogStudyReader(Catalog* catalog, storage::Database* db) : catalog_(catalog), db_(db) {}

  absl::StatusOr<v1::QueryResultsResponse> Results(const std::string& sweep_ref) override;
  absl::StatusOr<v1::DescribeJobResponse> Describe(const std::string& job_id) override;
  absl::StatusOr<v1::ListJobsResponse> Jobs(const std::string& sweep_ref) override;
  absl::StatusOr<v1::GetMetricsResponse> Metrics(const std::string& job_id,
                                                 const std::string& key) override;
  absl::StatusOr<std::string> Blob(const std::string& digest) override;

 private:
  Catalog* catalog_;
  storage::Database* db_;
};

}  // namespace stitchlab::server
