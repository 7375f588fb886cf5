#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "rpc/rpc_client.h"
#include "stitchlab/v1/service.grpc.pb.h"

namespace stitchlab::worker {

// The worker's side of WorkerService. Calls that fail because the coordinator cannot be reached
// (UNAVAILABLE, DEADLINE_EXCEEDED) are retried with exponential backoff (100 ms doubling to 2 s)
// for up to `retry_window_ms`, so a coordinator restart is ridden out. Thread-safe.
class WorkerClient {
 public:
  WorkerClient(std::shared_ptr<grpc::Channel> channel, std::string token,
               int64_t retry_window_ms = 300'000);

  absl::StatusOr<v1::RegisterResponse> Register(const v1::RegisterRequest& request);
  absl::StatusOr<std::optional<v1::LeasedJob>> Lease(const v1::LeaseRequest& request);
  absl::StatusOr<v1::HeartbeatResponse> Heartbeat(const v1::HeartbeatRequest& request);
  absl::Status ReportMetrics(const v1::ReportMetricsRequest& request);
  absl::Status SaveCheckpoint(const v1::SaveCheckpointRequest& request);
  absl::StatusOr<std::string> PutBlob(const std::string& data);
  // A blob the held job `job_id` (lease `token`) may read: one of its inputs or checkpoints.
  absl::StatusOr<std::string> GetBlob(const std::string& digest, const std::string& job_id,
                                      uint64_t token);
  absl::StatusOr<v1::CompleteResponse> Complete(const v1::CompleteRequest& request);
  absl::StatusOr<v1::FailResponse> Fail(const v1::FailRequest& request);

  // Ends retry loops early (shutdown).
  void Abandon() { abandoned_ = true; }

 private:
  template <typename F>
  absl::Status Retrying(F&& call);

  std::unique_ptr<v1::WorkerService::Stub> stub_;
  const std::string token_;
  const int64_t retry_window_ms_;
  std::atomic<bool> abandoned_{false};
};

}  // namespace stitchlab::worker
