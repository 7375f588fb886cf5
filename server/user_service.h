#pragma once

#include "server/auth.h"
#include "server/catalog.h"
#include "server/scheduler.h"
#include "stitchlab/v1/service.grpc.pb.h"

namespace stitchlab::server {

// The RPC edge for users: checks the token's role, converts, and delegates to the Scheduler
// (changes) or the Catalog (queries). Holds no state of its own; thread-safe.
class UserService final : public v1::UserService::Service {
 public:
  // Every pointer must outlive the service.
  UserService(Scheduler* scheduler, Catalog* catalog, storage::Database* db,
              const TokenTable* tokens)
      : scheduler_(scheduler), catalog_(catalog), db_(db), tokens_(tokens) {}

  grpc::Status SubmitSweep(grpc::ServerContext* context, const v1::SubmitSweepRequest* request,
                           v1::SubmitSweepResponse* response) override;
  grpc::Status ValidateSweep(grpc::ServerContext* context, const v1::ValidateSweepRequest* request,
                             v1::ValidateSweepResponse* response) override;
  grpc::Status ListSweeps(grpc::ServerContext* context, const v1::ListSweepsRequest* request,
                          v1::ListSweepsResponse* response) override;
  grpc::Status GetSweepStatus(grpc::ServerContext* context,
                              const v1::GetSweepStatusRequest* request,
                              v1::SweepStatus* response) override;
  grpc::Status GetSweepSpec(grpc::ServerContext* context, const v1::GetSweepSpecRequest* request,
                            v1::SweepSpec* response) override;
  grpc::Status WatchSweep(grpc::ServerContext* context, const v1::WatchSweepRequest* request,
                          grpc::ServerWriter<v1::SweepStatus>* writer) override;
  grpc::Status CancelSweep(grpc::ServerContext* context, const v1::CancelSweepRequest* request,
                           v1::CancelSweepResponse* response) override;
  grpc::Status SetSweepPriority(grpc::ServerContext* context,
                                const v1::SetSweepPriorityRequest* request,
                                v1::SetSweepPriorityResponse* response) override;
  grpc::Status ListJobs(grpc::ServerContext* context, const v1::ListJobsRequest* request,
                        v1::ListJobsResponse* response) override;
  grpc::Status DescribeJob(grpc::ServerContext* context, const v1::DescribeJobRequest* request,
                           v1::DescribeJobResponse* response) override;
  grpc::Status RetryJob(grpc::ServerContext* context, const v1::RetryJobRequest* request,
                        v1::RetryJobResponse* response) override;
  grpc::Status CancelJob(grpc::ServerContext* context, const v1::CancelJobRequest* request,
                         v1::CancelJobResponse* response) override;
  grpc::Status GetMetrics(grpc::ServerContext* context, const v1::GetMetricsRequest* request,
                          v1::GetMetricsResponse* response) override;
  grpc::Status QueryResults(grpc::ServerContext* context, const v1::QueryResultsRequest* request,
                            v1::QueryResultsResponse* response) override;
  grpc::Status GetBlob(grpc::ServerContext* context, const v1::GetBlobRequest* request,
                       grpc::ServerWriter<v1::BlobChunk>* writer) override;
  grpc::Status ListWorkers(grpc::ServerContext* context, const v1::ListWorkersRequest* request,
                           v1::ListWorkersResponse* response) override;

 private:
  grpc::Status Allow(grpc::ServerContext* context) const {
    return Authorize(*context, *tokens_, {Role::kUser});
  }

  Scheduler* scheduler_;
  Catalog* catalog_;
  storage::Database* db_;
  const TokenTable* tokens_;
};

}  // namespace stitchlab::server
