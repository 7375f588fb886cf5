#include "client/cli_study_reader.h"

#include <limits>

namespace stitchlab::client {

template <typename Request, typename Response>
absl::StatusOr<Response> CliStudyReader::Call(UnaryMethod<Request, Response> method,
                                              const Request& request) {
  if (stub_ == nullptr) {
    absl::StatusOr<std::unique_ptr<UserStub>> stub = cli_.Stub();
    if (!stub.ok()) return stub.status();
    stub_ = *std::move(stub);
  }
  Response response;
  if (absl::Status s = cli_.Call(*stub_, method, request, &response); !s.ok()) return s;
  return response;
}

absl::StatusOr<v1::QueryResultsResponse> CliStudyReader::Results(const std::string& sweep_ref) {
  v1::QueryResultsRequest request;
  request.mutable_sweep()->set_ref(sweep_ref);
  return Call(&UserStub::QueryResults, request);
}

absl::StatusOr<v1::DescribeJobResponse> CliStudyReader::Describe(const std::string& job_id) {
  v1::DescribeJobRequest request;
  request.set_job_id(job_id);
  return Call(&UserStub::DescribeJob, request);
}

absl::StatusOr<v1::ListJobsResponse> CliStudyReader::Jobs(const std::string& sweep_ref) {
  v1::ListJobsRequest request;
  request.mutable_sweep()->set_ref(sweep_ref);
  request.set_limit(std::numeric_limits<int32_t>::max());
  return Call(&UserStub::ListJobs, request);
}

absl::StatusOr<v1::GetMetricsResponse> CliStudyReader::Metrics(const std::string& job_id,
                                                               const std::string& key) {
  v1::GetMetricsRequest request;
  request.set_job_id(job_id);
  request.set_key(key);
  return Call(&UserStub::GetMetrics, request);
}

absl::StatusOr<std::string> CliStudyReader::Blob(const std::string& digest) {
  return cli_.FetchBlob(digest);
}

}  // namespace stitchlab::client
