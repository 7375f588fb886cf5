#include "server/user_service.h"

#include "results/result_filter.h"
#include "rpc/grpc_status.h"
#include "server/blob_transfer.h"
#include "sweep/sweep_file.h"

namespace stitchlab::server {
namespace {

// Runs `fn` (returning absl::StatusOr<T>) and moves its value into `*response`.
template <typename T, typename F>
grpc::Status Answer(T* response, F&& fn) {
  absl::StatusOr<T> result = fn();
  if (!result.ok()) return ToGrpc(result.status());
  *response = *std::move(result);
  return grpc::Status::OK;
}

}  // namespace

grpc::Status UserService::SubmitSweep(grpc::ServerContext* context,
                                      const v1::SubmitSweepRequest* request,
                                      v1::SubmitSweepResponse* response) {
  STITCHLAB_ALLOW(context);
  v1::SweepSpec expanded;
  const v1::SweepSpec* spec = &request->spec();
  if (spec->trials_size() == 0 && !request->sweep_file_text().empty()) {
    const std::string origin =
        request->sweep_file_origin().empty() ? "sweep_file_text" : request->sweep_file_origin();
    absl::StatusOr<v1::SweepSpec> parsed = ParseSweepText(request->sweep_file_text(), origin);
    if (!parsed.ok()) return ToGrpc(parsed.status());
    expanded = *std::move(parsed);
    spec = &expanded;
  }
  absl::StatusOr<Scheduler::SubmitOutcome> outcome = scheduler_->Submit(*spec);
  if (!outcome.ok()) return ToGrpc(outcome.status());
  *response->mutable_sweep() = outcome->sweep;
  response->set_jobs_created(outcome->created);
  response->set_jobs_reused(outcome->reused);
  return grpc::Status::OK;
}

grpc::Status UserService::ValidateSweep(grpc::ServerContext* context,
                                        const v1::ValidateSweepRequest* request,
                                        v1::ValidateSweepResponse* response) {
  STITCHLAB_ALLOW(context);
  return Answer(response, [&] { return scheduler_->DryRun(request->spec()); });
}

grpc::Status UserService::ListSweeps(grpc::ServerContext* context,
                                     const v1::ListSweepsRequest* request,
                                     v1::ListSweepsResponse* response) {
  STITCHLAB_ALLOW(context);
  if (request->limit() < 0) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        absl::StrCat("limit: must be >= 0, got ", request->limit()));
  }
  return Answer(response, [&] { return catalog_->ListSweeps(request->limit()); });
}

grpc::Status UserService::GetSweepStatus(grpc::ServerContext* context,
                                         const v1::GetSweepStatusRequest* request,
                                         v1::SweepStatus* response) {
  STITCHLAB_ALLOW(context);
  return Answer(response, [&] { return catalog_->Status(request->sweep().ref()); });
}

grpc::Status UserService::GetSweepSpec(grpc::ServerContext* context,
                                       const v1::GetSweepSpecRequest* request,
                                       v1::SweepSpec* response) {
  STITCHLAB_ALLOW(context);
  return Answer(response,
                [&] { return catalog_->Spec(request->sweep().ref(), request->trials()); });
}

grpc::Status UserService::WatchSweep(grpc::ServerContext* context,
                                     const v1::WatchSweepRequest* request,
                                     grpc::ServerWriter<v1::SweepStatus>* writer) {
  STITCHLAB_ALLOW(context);
  const int interval_ms = request->interval_ms() > 0 ? request->interval_ms() : 1000;
  for (;;) {
    const uint64_t seen = scheduler_->ChangeVersion();
    absl::StatusOr<v1::SweepStatus> status = catalog_->Status(request->sweep().ref());
    if (!status.ok()) return ToGrpc(status.status());
    if (!writer->Write(*status)) return grpc::Status::OK;  // The client went away.
    if (status->sweep().done()) return grpc::Status::OK;
    // Wake on the next change, but not more often than every 100 ms, nor less than interval.
    absl::SleepFor(absl::Milliseconds(std::min(100, interval_ms)));
    scheduler_->WaitForChange(seen, absl::Milliseconds(interval_ms));
    if (context->IsCancelled()) return grpc::Status::OK;
  }
}

grpc::Status UserService::CancelSweep(grpc::ServerContext* context,
                                      const v1::CancelSweepRequest* request,
                                      v1::CancelSweepResponse* response) {
  STITCHLAB_ALLOW(context);
  absl::StatusOr<int> cancelled = scheduler_->CancelSweep(request->sweep().ref());
  if (!cancelled.ok()) return ToGrpc(cancelled.status());
  response->set_jobs_cancelled(*cancelled);
  return grpc::Status::OK;
}

grpc::Status UserService::SetSweepPriority(grpc::ServerContext* context,
                                           const v1::SetSweepPriorityRequest* request,
                                           v1::SetSweepPriorityResponse* response) {
  STITCHLAB_ALLOW(context);
  absl::StatusOr<int> updated =
      scheduler_->SetSweepPriority(request->sweep().ref(), request->priority());
  if (!updated.ok()) return ToGrpc(updated.status());
  response->set_jobs_updated(*updated);
  return grpc::Status::OK;
}

grpc::Status UserService::ListJobs(grpc::ServerContext* context, const v1::ListJobsRequest* request,
                                   v1::ListJobsResponse* response) {
  STITCHLAB_ALLOW(context);
  if (request->limit() < 0) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        absl::StrCat("limit: must be >= 0, got ", request->limit()));
  }
  return Answer(response, [&] { return catalog_->ListJobs(*request); });
}

grpc::Status UserService::DescribeJob(grpc::ServerContext* context,
                                      const v1::DescribeJobRequest* request,
                                      v1::DescribeJobResponse* response) {
  STITCHLAB_ALLOW(context);
  return Answer(response, [&] { return catalog_->Describe(request->job_id()); });
}

grpc::Status UserService::RetryJob(grpc::ServerContext* context, const v1::RetryJobRequest* request,
                                   v1::RetryJobResponse* response) {
  STITCHLAB_ALLOW(context);
  absl::StatusOr<Scheduler::RetryOutcome> outcome = scheduler_->Retry(request->job_id());
  if (!outcome.ok()) return ToGrpc(outcome.status());
  *response->mutable_job() = outcome->job;
  response->set_descendants_reset(outcome->descendants_reset);
  return grpc::Status::OK;
}

grpc::Status UserService::CancelJob(grpc::ServerContext* context,
                                    const v1::CancelJobRequest* request,
                                    v1::CancelJobResponse* response) {
  STITCHLAB_ALLOW(context);
  absl::StatusOr<int> cancelled = scheduler_->CancelJob(request->job_id());
  if (!cancelled.ok()) return ToGrpc(cancelled.status());
  response->set_jobs_cancelled(*cancelled);
  return grpc::Status::OK;
}

grpc::Status UserService::GetMetrics(grpc::ServerContext* context,
                                     const v1::GetMetricsRequest* request,
                                     v1::GetMetricsResponse* response) {
  STITCHLAB_ALLOW(context);
  return Answer(response, [&] { return catalog_->Metrics(request->job_id(), request->key()); });
}

grpc::Status UserService::QueryResults(grpc::ServerContext* context,
                                       const v1::QueryResultsRequest* request,
                                       v1::QueryResultsResponse* response) {
  STITCHLAB_ALLOW(context);
  absl::StatusOr<ResultFilter> filter = ResultFilter::Parse(request->filter());
  if (!filter.ok()) return ToGrpc(filter.status());
  absl::StatusOr<v1::QueryResultsResponse> all = catalog_->Results(request->sweep().ref());
  if (!all.ok()) return ToGrpc(all.status());
  for (v1::ResultRow& row : *all->mutable_rows()) {
    if (filter->Matches(row)) *response->add_rows() = std::move(row);
  }
  return grpc::Status::OK;
}

grpc::Status UserService::GetBlob(grpc::ServerContext* context, const v1::GetBlobRequest* request,
                                  grpc::ServerWriter<v1::BlobChunk>* writer) {
  STITCHLAB_ALLOW(context);
  return ServeGetBlob(*context, *tokens_, *request, scheduler_, db_, writer);
}

grpc::Status UserService::ListWorkers(grpc::ServerContext* context,
                                      const v1::ListWorkersRequest* request,
                                      v1::ListWorkersResponse* response) {
  STITCHLAB_ALLOW(context);
  return Answer(response, [&] { return catalog_->Workers(); });
}

}  // namespace stitchlab::server
