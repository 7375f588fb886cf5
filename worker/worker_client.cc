#include "worker/worker_client.h"

#include <chrono>
#include <thread>

#include "rpc/blob_stream.h"

namespace stitchlab::worker {
namespace {

constexpr int64_t kCallDeadlineMs = 60'000;

bool Unreachable(const absl::Status& s) {
  return absl::IsUnavailable(s) || absl::IsDeadlineExceeded(s);
}

}  // namespace

WorkerClient::WorkerClient(std::shared_ptr<grpc::Channel> channel, std::string token,
                           int64_t retry_window_ms)
    : stub_(v1::WorkerService::NewStub(channel)),
      token_(std::move(token)),
      retry_window_ms_(retry_window_ms) {}

template <typename F>
absl::Status WorkerClient::Retrying(F&& call) {
  const auto give_up =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(retry_window_ms_);
  int64_t backoff_ms = 100;
  for (;;) {
    grpc::ClientContext context;
    PrepareContext(&context, token_, kCallDeadlineMs);
    absl::Status status = call(context);
    if (!Unreachable(status) || abandoned_ || std::chrono::steady_clock::now() > give_up) {
      return status;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(backoff_ms));
    backoff_ms = std::min<int64_t>(2000, backoff_ms * 2);
  }
}

absl::StatusOr<v1::RegisterResponse> WorkerClient::Register(const v1::RegisterRequest& request) {
  v1::RegisterResponse response;
  absl::Status s = Retrying(
      [&](grpc::ClientContext& c) { return FromGrpc(stub_->Register(&c, request, &response)); });
  if (!s.ok()) return s;
  return response;
}

absl::StatusOr<std::optional<v1::LeasedJob>> WorkerClient::Lease(const v1::LeaseRequest& request) {
  v1::LeaseResponse response;
  absl::Status s = Retrying(
      [&](grpc::ClientContext& c) { return FromGrpc(stub_->Lease(&c, request, &response)); });
  if (!s.ok()) return s;
  if (!response.has_leased()) return std::nullopt;
  return std::move(*response.mutable_leased());
}

absl::StatusOr<v1::HeartbeatResponse> WorkerClient::Heartbeat(const v1::HeartbeatRequest& request) {
  // A heartbeat is not retried: the next one is due soon, and the lease outlives several misses.
  grpc::ClientContext context;
  PrepareContext(&context, token_, 10'000);
  v1::HeartbeatResponse response;
  absl::Status s = FromGrpc(stub_->Heartbeat(&context, request, &response));
  if (!s.ok()) return s;
  return response;
}

absl::Status WorkerClient::ReportMetrics(const v1::ReportMetricsRequest& request) {
  v1::ReportMetricsResponse response;
  return Retrying([&](grpc::ClientContext& c) {
    return FromGrpc(stub_->ReportMetrics(&c, request, &response));
  });
}

absl::Status WorkerClient::SaveCheckpoint(const v1::SaveCheckpointRequest& request) {
  v1::SaveCheckpointResponse response;
  return Retrying([&](grpc::ClientContext& c) {
    return FromGrpc(stub_->SaveCheckpoint(&c, request, &response));
  });
}

absl::StatusOr<std::string> WorkerClient::PutBlob(const std::string& data) {
  std::string digest;
  absl::Status s = Retrying([&](grpc::ClientContext& c) {
    v1::PutBlobResponse response;
    std::unique_ptr<grpc::ClientWriter<v1::BlobChunk>> writer = stub_->PutBlob(&c, &response);
    digest = WriteBlobStream(writer.get(), data);
    return FromGrpc(writer->Finish());
  });
  if (!s.ok()) return s;
  return digest;
}

absl::StatusOr<std::string> WorkerClient::GetBlob(const std::string& digest,
                                                  const std::string& job_id, uint64_t token) {
  std::string data;
  absl::Status s = Retrying([&](grpc::ClientContext& c) {
    v1::GetBlobRequest request;
    request.set_digest(digest);
    request.set_job_id(job_id);
    request.set_token(token);
    std::unique_ptr<grpc::ClientReader<v1::BlobChunk>> reader = stub_->GetBlob(&c, request);
    absl::StatusOr<std::string> read = ReadBlobStream(reader.get(), digest);
    if (read.ok()) data = *std::move(read);
    return read.status();
  });
  if (!s.ok()) return s;
  return data;
}

absl::StatusOr<v1::CompleteResponse> WorkerClient::Complete(const v1::CompleteRequest& request) {
  v1::CompleteResponse response;
  absl::Status s = Retrying(
      [&](grpc::ClientContext& c) { return FromGrpc(stub_->Complete(&c, request, &response)); });
  if (!s.ok()) return s;
  return response;
}

absl::StatusOr<v1::FailResponse> WorkerClient::Fail(const v1::FailRequest& request) {
  v1::FailResponse response;
  absl::Status s = Retrying(
      [&](grpc::ClientContext& c) { return FromGrpc(stub_->Fail(&c, request, &response)); });
  if (!s.ok()) return s;
  return response;
}

}  // namespace stitchlab::worker
