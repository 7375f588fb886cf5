#include "server/worker_service.h"

#include <map>
#include <vector>

#include "absl/strings/str_cat.h"
#include "rpc/grpc_status.h"
#include "server/blob_transfer.h"

namespace stitchlab::server {
namespace {

// The longest a Lease call may hold a connection waiting for work.
constexpr int kMaxLeaseWaitMs = 30'000;

}  // namespace

grpc::Status WorkerService::DoRegister(const grpc::ServerContextBase& context,
                                       const v1::RegisterRequest& request_ref,
                                       v1::RegisterResponse* response) {
  STITCHLAB_ALLOW(&context);
  const v1::RegisterRequest* request = &request_ref;
  if (request->name().size() > 200 || request->host().size() > 200) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "name/host: at most 200 characters");
  }
  if (request->threads() < 0 || request->threads() > 4096) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "threads: must be in [0, 4096]");
  }
  absl::StatusOr<std::string> id = scheduler_->RegisterWorker(*request);
  if (!id.ok()) return ToGrpc(id.status());
  response->set_worker_id(*id);
  response->set_lease_ms(static_cast<int32_t>(scheduler_->options().lease_ms));
  response->set_heartbeat_ms(static_cast<int32_t>(scheduler_->options().heartbeat_ms));
  return grpc::Status::OK;
}

grpc::Status WorkerService::CheckLeaseRequest(const v1::LeaseRequest& request,
                                              std::vector<v1::JobKind>* kinds) {
  if (request.wait_ms() < 0 || request.wait_ms() > kMaxLeaseWaitMs) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        absl::StrCat("wait_ms: must be in [0, ", kMaxLeaseWaitMs, "]"));
  }
  for (int kind : request.kinds()) {
    if (!v1::JobKind_IsValid(kind) || kind == v1::JOB_KIND_UNSPECIFIED) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                          absl::StrCat("kinds: unknown job kind ", kind));
    }
    kinds->push_back(static_cast<v1::JobKind>(kind));
  }
  return grpc::Status::OK;
}

grpc::Status WorkerService::Lease(grpc::ServerContext* context, const v1::LeaseRequest* request,
                                  v1::LeaseResponse* response) {
  STITCHLAB_ALLOW(context);
  std::vector<v1::JobKind> kinds;
  if (grpc::Status bad = CheckLeaseRequest(*request, &kinds); !bad.ok()) return bad;
  absl::StatusOr<std::optional<v1::LeasedJob>> leased =
      request->wait_ms() > 0 ? scheduler_->LeaseWait(request->worker_id(), kinds,
                                                     absl::Milliseconds(request->wait_ms()))
                             : scheduler_->Lease(request->worker_id(), kinds);
  if (!leased.ok()) return ToGrpc(leased.status());
  if (leased->has_value()) *response->mutable_leased() = **std::move(leased);
  return grpc::Status::OK;
}

grpc::Status WorkerService::DoHeartbeat(const grpc::ServerContextBase& context,
                                        const v1::HeartbeatRequest& request_ref,
                                        v1::HeartbeatResponse* response) {
  STITCHLAB_ALLOW(&context);
  const v1::HeartbeatRequest* request = &request_ref;
  auto outcome = scheduler_->Heartbeat(request->worker_id(), request->job_id(), request->token(),
                                       request->progress());
  if (!outcome.ok()) return ToGrpc(outcome.status());
  response->set_cancel(outcome->cancel);
  response->set_lease_expires_unix_ms(outcome->lease_expires_ms);
  return grpc::Status::OK;
}

grpc::Status WorkerService::DoReportMetrics(const grpc::ServerContextBase& context,
                                            const v1::ReportMetricsRequest& request_ref,
                                            v1::ReportMetricsResponse* response) {
  STITCHLAB_ALLOW(&context);
  const v1::ReportMetricsRequest* request = &request_ref;
  std::vector<v1::MetricPoint> points(request->points().begin(), request->points().end());
  absl::StatusOr<int> stored =
      scheduler_->ReportMetrics(request->job_id(), request->token(), points);
  if (!stored.ok()) return ToGrpc(stored.status());
  response->set_stored(*stored);
  return grpc::Status::OK;
}

grpc::Status WorkerService::DoSaveCheckpoint(const grpc::ServerContextBase& context,
                                             const v1::SaveCheckpointRequest& request_ref,
                                             v1::SaveCheckpointResponse* response) {
  STITCHLAB_ALLOW(&context);
  const v1::SaveCheckpointRequest* request = &request_ref;
  absl::StatusOr<int> kept = scheduler_->SaveCheckpoint(request->job_id(), request->token(),
                                                        request->step(), request->digest());
  if (!kept.ok()) return ToGrpc(kept.status());
  response->set_kept(*kept);
  return grpc::Status::OK;
}

grpc::Status WorkerService::PutBlob(grpc::ServerContext* context,
                                    grpc::ServerReader<v1::BlobChunk>* reader,
                                    v1::PutBlobResponse* response) {
  STITCHLAB_ALLOW(context);
  return ReceiveBlob(db_, clock_, max_blob_bytes_, reader, response);
}

grpc::Status WorkerService::GetBlob(grpc::ServerContext* context, const v1::GetBlobRequest* request,
                                    grpc::ServerWriter<v1::BlobChunk>* writer) {
  STITCHLAB_ALLOW(context);
  return ServeGetBlob(*context, *tokens_, *request, scheduler_, db_, writer);
}

grpc::Status WorkerService::DoComplete(const grpc::ServerContextBase& context,
                                       const v1::CompleteRequest& request_ref,
                                       v1::CompleteResponse* response) {
  STITCHLAB_ALLOW(&context);
  const v1::CompleteRequest* request = &request_ref;
  std::map<std::string, std::string> outputs(request->outputs().begin(), request->outputs().end());
  if (!request->has_lease_next()) {
    return ToGrpc(
        scheduler_->Complete(request->job_id(), request->token(), outputs, request->result()));
  }
  std::vector<v1::JobKind> kinds;
  if (grpc::Status bad = CheckLeaseRequest(request->lease_next(), &kinds); !bad.ok()) return bad;
  absl::StatusOr<std::optional<v1::LeasedJob>> next =
      scheduler_->CompleteAndLease(request->job_id(), request->token(), outputs, request->result(),
                                   request->lease_next().worker_id(), kinds);
  if (!next.ok()) return ToGrpc(next.status());
  if (next->has_value()) *response->mutable_next() = **std::move(next);
  return grpc::Status::OK;
}

grpc::Status WorkerService::DoFail(const grpc::ServerContextBase& context,
                                   const v1::FailRequest& request_ref, v1::FailResponse* response) {
  STITCHLAB_ALLOW(&context);
  const v1::FailRequest* request = &request_ref;
  if (request->error().size() > 64 * 1024) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "error: at most 64 KiB");
  }
  if (request->release()) {
    response->set_will_retry(true);
    return ToGrpc(scheduler_->Release(request->job_id(), request->token()));
  }
  absl::StatusOr<bool> retry = scheduler_->Fail(request->job_id(), request->token(),
                                                request->error(), request->non_retryable());
  if (!retry.ok()) return ToGrpc(retry.status());
  response->set_will_retry(*retry);
  return grpc::Status::OK;
}

}  // namespace stitchlab::server
