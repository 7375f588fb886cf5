#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "common/clock.h"
#include "stitchlab/v1/service.pb.h"
#include "storage/database.h"

namespace stitchlab::server {

// Succeeded, failed or cancelled: no transition leaves these but an explicit retry.
bool IsFinalState(v1::JobState state);

struct SchedulerOptions {
  int64_t lease_ms = 30'000;
  int64_t heartbeat_ms = 10'000;
  // Retry n (1-based) waits base·2^(n−1), capped at max, times a factor in [1 − j, 1 + j].
  int64_t backoff_base_ms = 1'000;
  int64_t backoff_max_ms = 60'000;
  double backoff_jitter = 0.25;
  uint64_t jitter_seed = 0x5717c41ab;
  int default_max_attempts = 3;
  int default_keep_checkpoints = 3;
};

// The job state machine (docs/architecture.md §2–4) over the SQLite stores: submission with
// deduplication, leases with fencing tokens, heartbeats, retries with backoff, the dependency graph
// and cancellation. Plain C++: no gRPC types; time comes from the injected clock. Thread-safe:
// every operation is one Database transaction; the Database serialises them. Invariants: a job is
// LEASED iff it has an unexpired-or-unreaped lease whose token is the one stored; a job is READY
// only when all of its parents have SUCCEEDED; outputs and results of a job are written only by the
// holder of its current lease, in the transaction that completes it.
class Scheduler {
 public:
  // `db` and `clock` must outlive the scheduler.
  Scheduler(storage::Database* db, const Clock* clock, SchedulerOptions options = {});

  const SchedulerOptions& options() const { return options_; }

  struct SubmitOutcome {
    v1::Sweep sweep;
    int created = 0;
    int reused = 0;
  };
  absl::StatusOr<SubmitOutcome> Submit(const v1::SweepSpec& spec);
  // Validates and counts what Submit would create, writing nothing.
  absl::StatusOr<v1::ValidateSweepResponse> DryRun(const v1::SweepSpec& spec);

  absl::StatusOr<std::string> RegisterWorker(const v1::RegisterRequest& request);

  // ---- Leases (server/scheduler_leases.cc) --------------------------------------------------
  // The lifecycle of one attempt of a job:
  //   grant      Lease picks the highest-priority READY job whose backoff has ended, in one
  //              transaction: attempt + 1, a fencing token greater than every token issued
  //              before (seeded from the database after a restart), expiry now + lease_ms.
  //   heartbeat  Heartbeat extends the expiry and stores progress, only for the current token.
  //   fencing    Every write of a leased job (metrics, checkpoints, Complete, Fail, Release)
  //              goes through HeldJob: the token must be the stored one, the job LEASED and the
  //              lease unexpired. A superseded attempt's writes are refused, never merged.
  //   expiry     ReapExpiredLeases returns expired leases to READY with backoff, or FAILED when
  //              attempts are spent (taking the job's unfinished descendants down with it). The
  //              coordinator reaps once at start-up, before it serves, and then every
  //              reap_interval_ms; leases still valid across a restart are honoured.
  //   release    Release gives a job back unfinished: READY at once, the attempt not counted.
  // Backoff after the n-th failed attempt: backoff_base_ms · 2^(n−1), capped at backoff_max_ms,
  // times a uniform jitter factor in [1 − backoff_jitter, 1 + backoff_jitter].

  // The next ready job for the worker, leased to it; nullopt when none is ready.
  absl::StatusOr<std::optional<v1::LeasedJob>> Lease(const std::string& worker_id,
                                                     const std::vector<v1::JobKind>& kinds);
  // As Lease, but waits (real time) up to `wait` for a job to become ready.
  absl::StatusOr<std::optional<v1::LeasedJob>> LeaseWait(const std::string& worker_id,
                                                         const std::vector<v1::JobKind>& kinds,
                                                         absl::Duration wait);

  struct HeartbeatOutcome {
    bool cancel = false;
    int64_t lease_expires_ms = 0;
  };
  // Extends the lease. FAILED_PRECONDITION if `token` is not the job's current, live lease.
  absl::StatusOr<HeartbeatOutcome> Heartbeat(const std::string& worker_id,
                                             const std::string& job_id, uint64_t token,
                                             const v1::Progress& progress);
  // Returns whether the job will be retried.
  absl::StatusOr<bool> Fail(const std::string& job_id, uint64_t token, const std::string& error,
                            bool non_retryable);
  // The worker gives the job back unfinished (it is shutting down): ready again at once, and
  // the attempt does not count.
  absl::Status Release(const std::string& job_id, uint64_t token);
  // Returns leases past their expiry to the queue (or fails the job when attempts are spent).
  absl::StatusOr<int> ReapExpiredLeases();
  // The job, if `token` is its current, unexpired lease; FAILED_PRECONDITION otherwise. Call
  // inside a Database transaction or read.
  absl::StatusOr<v1::Job> HeldJob(const std::string& job_id, uint64_t token);

  // ---- Writes of the lease holder (server/scheduler.cc) --------------------------------------
  absl::StatusOr<int> ReportMetrics(const std::string& job_id, uint64_t token,
                                    const std::vector<v1::MetricPoint>& points);
  absl::StatusOr<int> SaveCheckpoint(const std::string& job_id, uint64_t token, int64_t step,
                                     const std::string& digest);
  // Marks the job succeeded with its outputs (digests of stored blobs) and result, and makes
  // children whose parents all succeeded ready.
  absl::Status Complete(const std::string& job_id, uint64_t token,
                        const std::map<std::string, std::string>& outputs,
                        const v1::JobResult& result);
  // Complete, then lease the worker's next job, in one transaction. A failure of the lease half
  // (e.g. an unknown kind) leaves the completion committed and returns no next job.
  absl::StatusOr<std::optional<v1::LeasedJob>> CompleteAndLease(
      const std::string& job_id, uint64_t token, const std::map<std::string, std::string>& outputs,
      const v1::JobResult& result, const std::string& worker_id,
      const std::vector<v1::JobKind>& kinds);

  // ---- Steering (server/scheduler_steering.cc) -----------------------------------------------
  // Cancels a job that has not finished, and its unfinished descendants.
  absl::StatusOr<int> CancelJob(const std::string& job_id);
  absl::StatusOr<int> CancelSweep(const std::string& sweep_ref);
  // Sets the priority of the sweep's waiting jobs (SetSweepPriorityRequest); how many changed.
  // INVALID_ARGUMENT naming `priority` out of [-1000, 1000].
  absl::StatusOr<int> SetSweepPriority(const std::string& sweep_ref, int priority);
  struct RetryOutcome {
    v1::Job job;
    int descendants_reset = 0;
  };
  // Puts a failed or cancelled job back in the queue with fresh attempts, and resets the
  // descendants that it took down with it.
  absl::StatusOr<RetryOutcome> Retry(const std::string& job_id);

  // A counter that increases on every state change; WaitForChange blocks until it passes `seen`
  // or `timeout` elapses, and returns the current value.
  uint64_t ChangeVersion();
  uint64_t WaitForChange(uint64_t seen, absl::Duration timeout);

 private:
  absl::Status Transition(v1::Job& job, v1::JobState to, const std::string& detail);
  absl::Status CompleteInTransaction(const std::string& job_id, uint64_t token,
                                     const std::map<std::string, std::string>& outputs,
                                     const v1::JobResult& result);
  absl::StatusOr<std::optional<v1::LeasedJob>> LeaseInTransaction(
      const std::string& worker_id, const std::vector<v1::JobKind>& kinds);
  absl::StatusOr<bool> RetryOrFail(v1::Job& job, const std::string& error, bool non_retryable);
  absl::Status MarkDescendants(const std::string& job_id, v1::JobState to,
                               const std::string& detail, int* count);
  absl::StatusOr<v1::JobState> InitialState(const v1::Job& job);
  // Creates the job of a stage, or revives an existing failed/cancelled one; true if created.
  absl::StatusOr<bool> Upsert(const v1::StageSpec& stage, const std::string& id,
                              const std::vector<std::string>& parents, int64_t now);
  absl::Status PromoteChildren(const std::string& job_id);
  int64_t BackoffMs(int attempt);
  void NotifyChange();

  storage::Database* db_;
  const Clock* clock_;
  const SchedulerOptions options_;

  // The next fencing token; 0 until the first lease seeds it from the database. Guarded by the
  // Database's lock (only touched inside transactions).
  uint64_t next_token_ = 0;

  absl::Mutex jitter_mu_;
  std::mt19937_64 jitter_rng_ ABSL_GUARDED_BY(jitter_mu_);

  absl::Mutex change_mu_;
  absl::CondVar change_cv_;
  uint64_t change_version_ ABSL_GUARDED_BY(change_mu_) = 0;
};

}  // namespace stitchlab::server
