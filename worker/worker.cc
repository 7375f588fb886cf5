#include "worker/worker.h"

#include <chrono>

#include "absl/strings/str_cat.h"
#include "common/logging.h"
#include "proto/names.h"
#include "proto/unknown_fields.h"
#include "spdlog/spdlog.h"
#include "worker/job_session.h"

namespace stitchlab::worker {

Worker::Worker(WorkerClient* client, const RunnerRegistry* registry, WorkerOptions options)
    : client_(client),
      registry_(registry),
      options_(std::move(options)),
      kinds_(options_.kinds.empty() ? registry->kinds() : options_.kinds) {}

absl::Status Worker::Register() {
  v1::RegisterRequest request;
  request.set_name(options_.name);
  request.set_host(options_.host);
  request.set_threads(options_.threads);
  absl::StatusOr<v1::RegisterResponse> response = client_->Register(request);
  if (!response.ok()) return response.status();
  worker_id_ = response->worker_id();
  heartbeat_ms_ = std::max(50, response->heartbeat_ms());
  spdlog::info("registered as {} (heartbeat every {} ms)", worker_id_, heartbeat_ms_);
  return absl::OkStatus();
}

v1::LeaseRequest Worker::LeaseRequestFor(int wait_ms) const {
  v1::LeaseRequest request;
  request.set_worker_id(worker_id_);
  for (v1::JobKind kind : kinds_) request.add_kinds(kind);
  request.set_wait_ms(wait_ms);
  return request;
}

absl::Status Worker::Run() {
  if (absl::Status s = Register(); !s.ok()) return s;
  auto last_job = std::chrono::steady_clock::now();
  std::optional<v1::LeasedJob> next;
  while (!draining_) {
    if (options_.max_jobs > 0 && jobs_done_ >= options_.max_jobs) break;
    if (!next) {
      absl::StatusOr<std::optional<v1::LeasedJob>> leased = client_->Lease(LeaseRequestFor(2000));
      if (absl::IsNotFound(leased.status())) {  // The coordinator forgot us: a new database.
        if (absl::Status s = Register(); !s.ok()) return s;
        continue;
      }
      if (!leased.ok()) return leased.status();
      next = *std::move(leased);
    }
    if (!next) {
      const double idle_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - last_job).count();
      if (options_.idle_exit_s > 0 && idle_s >= options_.idle_exit_s) {
        spdlog::info("idle for {:.1f} s: exiting", idle_s);
        break;
      }
      continue;
    }
    absl::StatusOr<std::optional<v1::LeasedJob>> after = RunJob(*std::move(next));
    next.reset();
    last_job = std::chrono::steady_clock::now();
    if (!after.ok()) return after.status();
    next = *std::move(after);
  }
  if (next) {  // Leased with the last completion but never started: give it back.
    v1::FailRequest release;
    release.set_job_id(next->job().id());
    release.set_token(next->job().lease().token());
    release.set_release(true);
    client_->Fail(release).IgnoreError();
  }
  return absl::OkStatus();
}

absl::StatusOr<std::optional<v1::LeasedJob>> Worker::RunJob(v1::LeasedJob leased) {
  const v1::Job job = leased.job();
  ScopedLogContext log_context(job.id(), job.attempt());
  spdlog::info("job {} ({}) attempt {}: started", job.id(), KindName(job.kind()), job.attempt());
  JobSession session(client_, worker_id_, std::move(leased), heartbeat_ms_, options_.threads,
                     &draining_);
  Runner* runner = registry_->Find(job.kind());
  absl::StatusOr<JobOutcome> outcome;
  if (const std::optional<std::string> unknown = FirstUnknownField(job.spec())) {
    outcome = absl::FailedPreconditionError(
        absl::StrCat("job spec: ", *unknown,
                     " is unknown to this worker, which predates the coordinator; upgrade it"));
  } else if (runner == nullptr) {
    outcome = absl::UnimplementedError(
        absl::StrCat("no runner for job kind ", KindName(job.kind()), " on this worker"));
  } else {
    outcome = runner->Run(session);
  }
  ++jobs_done_;
  if (session.cancelled() || session.lease_lost()) {
    spdlog::info("job {}: {}; nothing reported", job.id(),
                 session.cancelled() ? "cancelled" : "lease lost");
    return std::nullopt;
  }
  v1::FailRequest fail;
  fail.set_job_id(job.id());
  fail.set_token(job.lease().token());
  if (draining_ && !outcome.ok()) {
    fail.set_release(true);
    fail.set_error("worker shutting down");
    spdlog::info("job {}: released (worker shutting down)", job.id());
    absl::StatusOr<v1::FailResponse> released = client_->Fail(fail);
    return released.ok() || absl::IsFailedPrecondition(released.status())
               ? absl::StatusOr<std::optional<v1::LeasedJob>>(std::nullopt)
               : released.status();
  }
  if (!outcome.ok()) {
    fail.set_error(std::string(outcome.status().message()));
    fail.set_non_retryable(!IsRetryable(outcome.status()));
    spdlog::warn("job {}: failed: {}", job.id(), outcome.status().ToString());
    absl::StatusOr<v1::FailResponse> failed = client_->Fail(fail);
    if (!failed.ok() && !absl::IsFailedPrecondition(failed.status())) return failed.status();
    return std::nullopt;
  }
  v1::CompleteRequest complete;
  complete.set_job_id(job.id());
  complete.set_token(job.lease().token());
  complete.mutable_outputs()->insert(outcome->outputs.begin(), outcome->outputs.end());
  *complete.mutable_result() = outcome->result;
  const bool want_more = !draining_ && (options_.max_jobs == 0 || jobs_done_ < options_.max_jobs);
  if (want_more) *complete.mutable_lease_next() = LeaseRequestFor(0);
  absl::StatusOr<v1::CompleteResponse> completed = client_->Complete(complete);
  if (!completed.ok()) {
    // FAILED_PRECONDITION: a newer attempt owns the job (or an earlier, lost reply already
    // completed it); either way this attempt's outputs must not count.
    if (absl::IsFailedPrecondition(completed.status())) {
      spdlog::warn("job {}: completion refused: {}", job.id(), completed.status().ToString());
      return std::nullopt;
    }
    return completed.status();
  }
  spdlog::info("job {}: succeeded", job.id());
  if (completed->has_next()) return std::move(*completed->mutable_next());
  return std::nullopt;
}

}  // namespace stitchlab::worker
