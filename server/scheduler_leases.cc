// The lease lifecycle of Scheduler (server/scheduler.h, "Leases"): grant, heartbeat, fencing,
// release, failure with retry and backoff, and the reaping of expired leases.
#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "proto/names.h"
#include "server/scheduler.h"
#include "storage/job_store.h"
#include "storage/worker_store.h"

namespace stitchlab::server {

absl::StatusOr<std::optional<v1::LeasedJob>> Scheduler::LeaseInTransaction(
    const std::string& worker_id, const std::vector<v1::JobKind>& kinds) {
  storage::JobStore jobs(db_);
  const int64_t now = clock_->NowMs();
  STITCHLAB_ASSIGN_OR_RETURN(std::optional<std::string> id, jobs.NextReady(now, kinds));
  if (!id) {
    STITCHLAB_RETURN_IF_ERROR(storage::WorkerStore(db_).TouchIdle(worker_id, now, 5000));
    return std::nullopt;
  }
  STITCHLAB_ASSIGN_OR_RETURN(v1::Job job, jobs.Get(*id));
  if (next_token_ == 0) {
    STITCHLAB_ASSIGN_OR_RETURN(const uint64_t max_token, jobs.MaxLeaseToken());
    next_token_ = max_token + 1;
  }
  const uint64_t token = next_token_++;
  job.set_attempt(job.attempt() + 1);
  v1::Lease* lease = job.mutable_lease();
  lease->set_worker_id(worker_id);
  lease->set_token(token);
  lease->set_expires_unix_ms(now + options_.lease_ms);
  job.set_started_unix_ms(now);
  job.clear_progress();
  STITCHLAB_RETURN_IF_ERROR(
      Transition(job, v1::JOB_STATE_LEASED, absl::StrCat("leased to ", worker_id)));
  STITCHLAB_RETURN_IF_ERROR(storage::WorkerStore(db_).Touch(worker_id, now, job.id()));
  v1::LeasedJob leased;
  for (const std::string& parent_id : job.parent_ids()) {
    STITCHLAB_ASSIGN_OR_RETURN(v1::Job parent, jobs.Get(parent_id));
    for (const auto& [name, digest] : parent.outputs())
      leased.mutable_inputs()->insert({name, digest});
  }
  leased.set_resume_checkpoint(job.latest_checkpoint());
  *leased.mutable_job() = std::move(job);
  return leased;
}

absl::StatusOr<std::optional<v1::LeasedJob>> Scheduler::Lease(
    const std::string& worker_id, const std::vector<v1::JobKind>& kinds) {
  auto leased = db_->Transaction([&] { return LeaseInTransaction(worker_id, kinds); });
  if (leased.ok() && leased->has_value()) NotifyChange();
  return leased;
}

absl::StatusOr<std::optional<v1::LeasedJob>> Scheduler::LeaseWait(
    const std::string& worker_id, const std::vector<v1::JobKind>& kinds, absl::Duration wait) {
  const absl::Time deadline = absl::Now() + wait;
  for (;;) {
    const uint64_t seen = ChangeVersion();
    STITCHLAB_ASSIGN_OR_RETURN(std::optional<v1::LeasedJob> leased, Lease(worker_id, kinds));
    if (leased || absl::Now() >= deadline) return leased;
    // Wake on the next state change, or when a job's retry backoff ends (no change marks that).
    absl::Duration timeout = deadline - absl::Now();
    auto backoff_end =
        db_->Read([&] { return storage::JobStore(db_).NextBackoffEnd(clock_->NowMs()); });
    if (backoff_end.ok() && backoff_end->has_value()) {
      timeout = std::min(timeout, absl::Milliseconds(**backoff_end - clock_->NowMs() + 1));
    }
    WaitForChange(seen, timeout);
  }
}

absl::StatusOr<v1::Job> Scheduler::HeldJob(const std::string& job_id, uint64_t token) {
  STITCHLAB_ASSIGN_OR_RETURN(v1::Job job, storage::JobStore(db_).GetRow(job_id));
  if (job.lease().token() != token) {
    return absl::FailedPreconditionError(
        absl::StrCat("job ", job_id, ": lease token ", token,
                     " is not the current lease; this attempt was superseded"));
  }
  if (job.state() != v1::JOB_STATE_LEASED) {
    return absl::FailedPreconditionError(
        absl::StrCat("job ", job_id, ": not leased (", StateName(job.state()), ")"));
  }
  if (job.lease().expires_unix_ms() < clock_->NowMs()) {
    return absl::FailedPreconditionError(absl::StrCat("job ", job_id, ": lease expired"));
  }
  return job;
}

absl::StatusOr<Scheduler::HeartbeatOutcome> Scheduler::Heartbeat(const std::string& worker_id,
                                                                 const std::string& job_id,
                                                                 uint64_t token,
                                                                 const v1::Progress& progress) {
  return db_->Transaction([&]() -> absl::StatusOr<HeartbeatOutcome> {
    const int64_t now = clock_->NowMs();
    STITCHLAB_RETURN_IF_ERROR(storage::WorkerStore(db_).Touch(worker_id, now, job_id));
    STITCHLAB_ASSIGN_OR_RETURN(v1::Job job, storage::JobStore(db_).GetRow(job_id));
    if (job.state() == v1::JOB_STATE_CANCELLED && job.lease().token() == token) {
      return HeartbeatOutcome{true, 0};
    }
    STITCHLAB_ASSIGN_OR_RETURN(job, HeldJob(job_id, token));
    job.mutable_lease()->set_expires_unix_ms(now + options_.lease_ms);
    *job.mutable_progress() = progress;
    job.set_updated_unix_ms(now);
    STITCHLAB_RETURN_IF_ERROR(storage::JobStore(db_).Update(job));
    NotifyChange();
    return HeartbeatOutcome{false, job.lease().expires_unix_ms()};
  });
}

int64_t Scheduler::BackoffMs(int attempt) {
  const double exponential =
      static_cast<double>(options_.backoff_base_ms) * std::pow(2.0, std::max(0, attempt - 1));
  const double capped = std::min(exponential, static_cast<double>(options_.backoff_max_ms));
  absl::MutexLock lock(&jitter_mu_);
  std::uniform_real_distribution<double> factor(1.0 - options_.backoff_jitter,
                                                1.0 + options_.backoff_jitter);
  return static_cast<int64_t>(capped * factor(jitter_rng_));
}

absl::StatusOr<bool> Scheduler::RetryOrFail(v1::Job& job, const std::string& error,
                                            bool non_retryable) {
  job.set_error(error);
  job.mutable_lease()->set_expires_unix_ms(0);
  if (!non_retryable && job.attempt() < job.max_attempts()) {
    job.set_not_before_unix_ms(clock_->NowMs() + BackoffMs(job.attempt()));
    STITCHLAB_RETURN_IF_ERROR(Transition(job, v1::JOB_STATE_READY, "retry after: " + error));
    return true;
  }
  const std::string why = non_retryable ? "non-retryable: " : "attempts exhausted: ";
  STITCHLAB_RETURN_IF_ERROR(Transition(job, v1::JOB_STATE_FAILED, why + error));
  int marked = 0;
  STITCHLAB_RETURN_IF_ERROR(MarkDescendants(job.id(), v1::JOB_STATE_FAILED,
                                            absl::StrCat("parent ", job.id(), " failed"), &marked));
  return false;
}

absl::StatusOr<bool> Scheduler::Fail(const std::string& job_id, uint64_t token,
                                     const std::string& error, bool non_retryable) {
  auto retried = db_->Transaction([&]() -> absl::StatusOr<bool> {
    STITCHLAB_ASSIGN_OR_RETURN(v1::Job job, HeldJob(job_id, token));
    STITCHLAB_RETURN_IF_ERROR(
        storage::WorkerStore(db_).Touch(job.lease().worker_id(), clock_->NowMs(), ""));
    return RetryOrFail(job, error.empty() ? "failed (no reason given)" : error, non_retryable);
  });
  if (retried.ok()) NotifyChange();
  return retried;
}

absl::Status Scheduler::Release(const std::string& job_id, uint64_t token) {
  absl::Status status = db_->Transaction([&]() -> absl::Status {
    STITCHLAB_ASSIGN_OR_RETURN(v1::Job job, HeldJob(job_id, token));
    STITCHLAB_RETURN_IF_ERROR(
        storage::WorkerStore(db_).Touch(job.lease().worker_id(), clock_->NowMs(), ""));
    job.set_attempt(std::max(0, job.attempt() - 1));
    job.set_not_before_unix_ms(0);
    job.mutable_lease()->set_expires_unix_ms(0);
    return Transition(job, v1::JOB_STATE_READY,
                      absl::StrCat("released by ", job.lease().worker_id()));
  });
  if (status.ok()) NotifyChange();
  return status;
}

absl::StatusOr<int> Scheduler::ReapExpiredLeases() {
  auto reaped = db_->Transaction([&]() -> absl::StatusOr<int> {
    storage::JobStore jobs(db_);
    STITCHLAB_ASSIGN_OR_RETURN(std::vector<std::string> expired,
                               jobs.ExpiredLeases(clock_->NowMs()));
    for (const std::string& id : expired) {
      STITCHLAB_ASSIGN_OR_RETURN(v1::Job job, jobs.Get(id));
      STITCHLAB_RETURN_IF_ERROR(
          RetryOrFail(job, absl::StrCat("lease of ", job.lease().worker_id(), " expired"), false)
              .status());
    }
    return static_cast<int>(expired.size());
  });
  if (reaped.ok() && *reaped > 0) NotifyChange();
  return reaped;
}

}  // namespace stitchlab::server
