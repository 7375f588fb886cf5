#include "server/dashboard_reader.h"

#include <limits>

#include "storage/blob_store.h"

namespace stitchlab::server {

absl::StatusOr<v1::QueryResultsResponse> CatalogStudyReader::Results(const std::string& sweep_ref) {
  return catalog_->Results(sweep_ref);
}

absl::StatusOr<v1::DescribeJobResponse> CatalogStudyReader::Describe(const std::string& job_id) {
  return catalog_->Describe(job_id);
}

absl::StatusOr<v1::ListJobsResponse> CatalogStudyReader::Jobs(const std::string& sweep_ref) {
  v1::ListJobsRequest request;
  request.mutable_sweep()->set_ref(sweep_ref);
  request.set_limit(std::numeric_limits<int32_t>::max());
  return catalog_->ListJobs(request);
}

absl::StatusOr<v1::GetMetricsResponse> CatalogStudyReader::Metrics(const std::string& job_id,
                                                                   const std::string& key) {
  return catalog_->Metrics(job_id, key);
}

absl::StatusOr<std::string> CatalogStudyReader::Blob(const std::string& digest) {
  return db_->Read([&] { return storage::BlobStore(db_).ReadAll(digest); });
}

}  // namespace stitchlab::server
