#include "server/dashboard_reader.h"

#include "storage/blob_store.h"

namespace stitchlab::server {

absl::StatusOr<v1::QueryResultsResponse> CatalogStudyReader::Results(const std::string& sweep_ref) {
  return catalog_->Results(sweep_ref);
}

absl::StatusOr<v1::DescribeJobResponse> CatalogStudyReader::Describe(const std::string& job_id) {
  return catalog_->Describe(job_id);
}

absl::StatusOr<v1::GetMetricsResponse> CatalogStudyReader::Metrics(const std::string& job_id,
                                                                   const std::string& key) {
  return catalog_->Metrics(job_id, key);
}

absl::StatusOr<std::string> CatalogStudyReader::Blob(const std::string& digest) {
  return db_->Read([&] { return storage::BlobStore(db_).ReadAll(digest); });
}

}  // namespace stitchlab::server
