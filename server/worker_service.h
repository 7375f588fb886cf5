#pragma once

#include "server/auth.h"
#include "server/scheduler.h"
#include "stitchlab/v1/service.grpc.pb.h"

namespace stitchlab::server {

// The RPC edge for workers: role check, argument checks, then the Scheduler. Thread-safe.
class WorkerService final : public v1::WorkerService::Service {
 public:
  // Every pointer must outlive the service.
  WorkerService(Scheduler* scheduler, storage::Database* db, const Clock* clock,
                const TokenTable* tokens, int64_t max_blob_bytes)
      : scheduler_(scheduler),
        db_(db),
        clock_(clock),
        tokens_(tokens),
        max_blob_bytes_(max_blob_bytes) {}

  grpc::Status Register(grpc::ServerContext* context, const v1::RegisterRequest* request,
                        v1::RegisterResponse* response) override;
  grpc::Status Lease(grpc::ServerContext* context, const v1::LeaseRequest* request,
                     v1::LeaseResponse* response) override;
  grpc::Status Heartbeat(grpc::ServerContext* context, const v1::HeartbeatRequest* request,
                         v1::HeartbeatResponse* response) override;
  grpc::Status ReportMetrics(grpc::ServerContext* context,
                             const v1::ReportMetricsRequest* request,
                             v1::ReportMetricsResponse* response) override;
  grpc::Status SaveCheckpoint(grpc::ServerContext* context,
                              const v1::SaveCheckpointRequest* request,
                              v1::SaveCheckpointResponse* response) override;
  grpc::Status PutBlob(grpc::ServerContext* context, grpc::ServerReader<v1::BlobChunk>* reader,
                       v1::PutBlobResponse* response) override;
  grpc::Status GetBlob(grpc::ServerContext* context, const v1::GetBlobRequest* request,
                       grpc::ServerWriter<v1::BlobChunk>* writer) override;
  grpc::Status Complete(grpc::ServerContext* context, const v1::CompleteRequest* request,
                        v1::CompleteResponse* response) override;
  grpc::Status Fail(grpc::ServerContext* context, const v1::FailRequest* request,
                    v1::FailResponse* response) override;

 private:
  grpc::Status Allow(grpc::ServerContext* context) const {
    return Authorize(*context, *tokens_, {Role::kWorker});
  }
  grpc::Status LeaseInto(const v1::LeaseRequest& request, v1::LeasedJob* leased, bool* found);

  Scheduler* scheduler_;
  storage::Database* db_;
  const Clock* clock_;
  const TokenTable* tokens_;
  const int64_t max_blob_bytes_;
};

}  // namespace stitchlab::server
