#pragma once

#include <memory>
#include <string>

#include "client/cli_context.h"
#include "report/study_reader.h"

namespace stitchlab::client {

// A report's reads over the coordinator's UserService, with the CLI's channel and token, on one
// connection opened at the first call. `cli` must outlive the reader; not thread-safe.
class CliStudyReader : public report::StudyReader {
 public:
  explicit CliStudyReader(const CliContext& cli) : cli_(cli) {}

  absl::StatusOr<v1::QueryResultsResponse> Results(const std::string& sweep_ref) override;
  absl::StatusOr<v1::DescribeJobResponse> Describe(const std::string& job_id) override;
  absl::StatusOr<v1::ListJobsResponse> Jobs(const std::string& sweep_ref) override;
  absl::StatusOr<v1::GetMetricsResponse> Metrics(const std::string& job_id,
                                                 const std::string& key) override;
  absl::StatusOr<std::string> Blob(const std::string& digest) override;

 private:
  template <typename Request, typename Response>
  absl::StatusOr<Response> Call(UnaryMethod<Request, Response> method, const Request& request);

  const CliContext& cli_;
  std::unique_ptr<UserStub> stub_;
};

}  // namespace stitchlab::client
