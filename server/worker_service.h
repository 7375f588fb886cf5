#pragma once

#include "server/auth.h"
#include "server/scheduler.h"
#include "stitchlab/v1/service.grpc.pb.h"

namespace stitchlab::server {

// The hot, short unary methods run on gRPC's callback API: their handlers execute on the thread
// that read the request, saving the hand-off to a handler thread (two context switches per call).
// Lease (which may long-poll) and the blob streams stay on the synchronous thread pool.
using WorkerServiceBase =
    v1::WorkerService::WithCallbackMethod_Register<v1::WorkerService::WithCallbackMethod_Heartbeat<
        v1::WorkerService::WithCallbackMethod_ReportMetrics<
            v1::WorkerService::WithCallbackMethod_SaveCheckpoint<
                v1::WorkerService::WithCallbackMethod_Complete<
                    v1::WorkerService::WithCallbackMethod_Fail<v1::WorkerService::Service>>>>>>;

// The RPC edge for workers: role check, argument checks, then the Scheduler. Thread-safe.
class WorkerService final : public WorkerServiceBase {
 public:
  // Every pointer must outlive the service.
  WorkerService(Scheduler* scheduler, storage::Database* db, const Clock* clock,
                const TokenTable* tokens, int64_t max_blob_bytes)
      : scheduler_(scheduler),
        db_(db),
        clock_(clock),
        tokens_(tokens),
        max_blob_bytes_(max_blob_bytes) {}

  grpc::ServerUnaryReactor* Register(grpc::CallbackServerContext* context,
                                     const v1::RegisterRequest* request,
                                     v1::RegisterResponse* response) override {
    return Finish(context, DoRegister(*context, *request, response));
  }
  grpc::Status Lease(grpc::ServerContext* context, const v1::LeaseRequest* request,
                     v1::LeaseResponse* response) override;
  grpc::ServerUnaryReactor* Heartbeat(grpc::CallbackServerContext* context,
                                      const v1::HeartbeatRequest* request,
                                      v1::HeartbeatResponse* response) override {
    return Finish(context, DoHeartbeat(*context, *request, response));
  }
  grpc::ServerUnaryReactor* ReportMetrics(grpc::CallbackServerContext* context,
                                          const v1::ReportMetricsRequest* request,
                                          v1::ReportMetricsResponse* response) override {
    return Finish(context, DoReportMetrics(*context, *request, response));
  }
  grpc::ServerUnaryReactor* SaveCheckpoint(grpc::CallbackServerContext* context,
                                           const v1::SaveCheckpointRequest* request,
                                           v1::SaveCheckpointResponse* response) override {
    return Finish(context, DoSaveCheckpoint(*context, *request, response));
  }
  grpc::Status PutBlob(grpc::ServerContext* context, grpc::ServerReader<v1::BlobChunk>* reader,
                       v1::PutBlobResponse* response) override;
  grpc::Status GetBlob(grpc::ServerContext* context, const v1::GetBlobRequest* request,
                       grpc::ServerWriter<v1::BlobChunk>* writer) override;
  grpc::ServerUnaryReactor* Complete(grpc::CallbackServerContext* context,
                                     const v1::CompleteRequest* request,
                                     v1::CompleteResponse* response) override {
    return Finish(context, DoComplete(*context, *request, response));
  }
  grpc::ServerUnaryReactor* Fail(grpc::CallbackServerContext* context,
                                 const v1::FailRequest* request,
                                 v1::FailResponse* response) override {
    return Finish(context, DoFail(*context, *request, response));
  }

 private:
  grpc::Status Allow(const grpc::ServerContextBase* context) const {
    return Authorize(*context, *tokens_, {Role::kWorker});
  }
  static grpc::ServerUnaryReactor* Finish(grpc::CallbackServerContext* context,
                                          const grpc::Status& status) {
    grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
    reactor->Finish(status);
    return reactor;
  }
  grpc::Status DoRegister(const grpc::ServerContextBase& context,
                          const v1::RegisterRequest& request, v1::RegisterResponse* response);
  grpc::Status DoHeartbeat(const grpc::ServerContextBase& context,
                           const v1::HeartbeatRequest& request, v1::HeartbeatResponse* response);
  grpc::Status DoReportMetrics(const grpc::ServerContextBase& context,
                               const v1::ReportMetricsRequest& request,
                               v1::ReportMetricsResponse* response);
  grpc::Status DoSaveCheckpoint(const grpc::ServerContextBase& context,
                                const v1::SaveCheckpointRequest& request,
                                v1::SaveCheckpointResponse* response);
  grpc::Status DoComplete(const grpc::ServerContextBase& context,
                          const v1::CompleteRequest& request, v1::CompleteResponse* response);
  grpc::Status DoFail(const grpc::ServerContextBase& context, const v1::FailRequest& request,
                      v1::FailResponse* response);
  static grpc::Status CheckLeaseRequest(const v1::LeaseRequest& request,
                                        std::vector<v1::JobKind>* kinds);

  Scheduler* scheduler_;
  storage::Database* db_;
  const Clock* clock_;
  const TokenTable* tokens_;
  const int64_t max_blob_bytes_;
};

}  // namespace stitchlab::server
