#include "server/scheduler.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "proto/job_key.h"
#include "proto/names.h"
#include "proto/spec_validator.h"
#include "storage/blob_store.h"
#include "storage/event_log.h"
#include "storage/job_store.h"
#include "storage/metric_store.h"
#include "storage/result_store.h"
#include "storage/sweep_store.h"
#include "storage/worker_store.h"

namespace stitchlab::server {
namespace {

int KeepCheckpoints(const v1::Job& job, int fallback) {
  if (job.spec().has_train() && job.spec().train().train().keep_checkpoints() > 0) {
    return job.spec().train().train().keep_checkpoints();
  }
  return fallback;
}

int64_t SnapshotEvery(const v1::Job& job) {
  return job.spec().has_train() ? job.spec().train().train().snapshot_every() : 0;
}

}  // namespace

bool IsFinalState(v1::JobState state) {
  return state == v1::JOB_STATE_SUCCEEDED || state == v1::JOB_STATE_FAILED ||
         state == v1::JOB_STATE_CANCELLED;
}

Scheduler::Scheduler(storage::Database* db, const Clock* clock, SchedulerOptions options)
    : db_(db), clock_(clock), options_(options), jitter_rng_(options.jitter_seed) {}

absl::Status Scheduler::Transition(v1::Job& job, v1::JobState to, const std::string& detail) {
  v1::JobEvent event;
  event.set_unix_ms(clock_->NowMs());
  event.set_job_id(job.id());
  event.set_from_state(job.state());
  event.set_to_state(to);
  event.set_attempt(job.attempt());
  event.set_detail(detail);
  job.set_state(to);
  job.set_updated_unix_ms(event.unix_ms());
  STITCHLAB_RETURN_IF_ERROR(storage::JobStore(db_).Update(job));
  return storage::EventLog(db_).Append(event);
}

absl::StatusOr<v1::JobState> Scheduler::InitialState(const v1::Job& job) {
  storage::JobStore jobs(db_);
  for (const std::string& parent_id : job.parent_ids()) {
    STITCHLAB_ASSIGN_OR_RETURN(v1::Job parent, jobs.Get(parent_id));
    if (parent.state() != v1::JOB_STATE_SUCCEEDED) return v1::JOB_STATE_PENDING;
  }
  return v1::JOB_STATE_READY;
}

absl::StatusOr<Scheduler::SubmitOutcome> Scheduler::Submit(const v1::SweepSpec& spec) {
  STITCHLAB_RETURN_IF_ERROR(ValidateSweepSpec(spec));
  absl::StatusOr<SubmitOutcome> outcome = db_->Transaction([&]() -> absl::StatusOr<SubmitOutcome> {
    storage::SweepStore sweeps(db_);
    SubmitOutcome out;
    const int64_t now = clock_->NowMs();
    STITCHLAB_ASSIGN_OR_RETURN(const int64_t sweep_id, sweeps.InsertSweep(spec, now));
    std::set<std::string> seen;
    for (const v1::TrialSpec& trial : spec.trials()) {
      STITCHLAB_ASSIGN_OR_RETURN(const int64_t trial_id, sweeps.InsertTrial(sweep_id, trial));
      for (const StageJob& job : TrialJobs(trial)) {
        if (seen.insert(job.id).second) {
          STITCHLAB_ASSIGN_OR_RETURN(const bool created,
                                     Upsert(*job.stage, job.id, job.parent_ids, now));
          ++(created ? out.created : out.reused);
        }
        STITCHLAB_RETURN_IF_ERROR(sweeps.LinkStage(trial_id, job.stage->name(), job.id));
      }
    }
    STITCHLAB_ASSIGN_OR_RETURN(out.sweep, sweeps.Get(sweep_id));
    return out;
  });
  if (outcome.ok()) NotifyChange();
  return outcome;
}

absl::StatusOr<bool> Scheduler::Upsert(const v1::StageSpec& stage, const std::string& id,
                                       const std::vector<std::string>& parents, int64_t now) {
  storage::JobStore jobs(db_);
  STITCHLAB_ASSIGN_OR_RETURN(std::optional<v1::Job> existing, jobs.Find(id));
  if (existing) {
    // Resubmitting work that failed or was cancelled gives it fresh attempts at the priority it
    // is asked for now; work still waiting runs at the higher of the priorities asking for it.
    if (existing->state() == v1::JOB_STATE_FAILED || existing->state() == v1::JOB_STATE_CANCELLED) {
      existing->set_attempt(0);
      existing->set_not_before_unix_ms(0);
      existing->set_priority(stage.priority());
      STITCHLAB_ASSIGN_OR_RETURN(v1::JobState state, InitialState(*existing));
      STITCHLAB_RETURN_IF_ERROR(Transition(*existing, state, "resubmitted"));
    } else if ((existing->state() == v1::JOB_STATE_PENDING ||
                existing->state() == v1::JOB_STATE_READY) &&
               stage.priority() > existing->priority()) {
      existing->set_priority(stage.priority());
      STITCHLAB_RETURN_IF_ERROR(jobs.Update(*existing));
    }
    return false;
  }
  v1::Job job;
  job.set_id(id);
  job.set_kind(KindOf(stage.spec()));
  *job.mutable_spec() = stage.spec();
  job.set_priority(stage.priority());
  job.set_max_attempts(stage.max_attempts() > 0 ? stage.max_attempts()
                                                : options_.default_max_attempts);
  for (const std::string& parent : parents) job.add_parent_ids(parent);
  job.set_created_unix_ms(now);
  job.set_updated_unix_ms(now);
  STITCHLAB_ASSIGN_OR_RETURN(v1::JobState state, InitialState(job));
  job.set_state(state);
  STITCHLAB_RETURN_IF_ERROR(jobs.Insert(job));
  v1::JobEvent event;
  event.set_unix_ms(now);
  event.set_job_id(id);
  event.set_to_state(state);
  event.set_detail("submitted");
  STITCHLAB_RETURN_IF_ERROR(storage::EventLog(db_).Append(event));
  return true;
}

absl::StatusOr<v1::ValidateSweepResponse> Scheduler::DryRun(const v1::SweepSpec& spec) {
  STITCHLAB_RETURN_IF_ERROR(ValidateSweepSpec(spec));
  return db_->Read([&]() -> absl::StatusOr<v1::ValidateSweepResponse> {
    storage::JobStore jobs(db_);
    v1::ValidateSweepResponse response;
    response.set_trials(spec.trials_size());
    std::set<std::string> seen;
    for (const v1::TrialSpec& trial : spec.trials()) {
      for (const StageJob& job : TrialJobs(trial)) {
        if (!seen.insert(job.id).second) continue;
        STITCHLAB_ASSIGN_OR_RETURN(std::optional<v1::Job> existing, jobs.Find(job.id));
        if (existing) response.set_jobs_already_stored(response.jobs_already_stored() + 1);
      }
    }
    response.set_distinct_jobs(static_cast<int32_t>(seen.size()));
    return response;
  });
}

absl::StatusOr<std::string> Scheduler::RegisterWorker(const v1::RegisterRequest& request) {
  return db_->Transaction([&]() -> absl::StatusOr<std::string> {
    return storage::WorkerStore(db_).Register(request, clock_->NowMs());
  });
}

absl::StatusOr<int> Scheduler::ReportMetrics(const std::string& job_id, uint64_t token,
                                             const std::vector<v1::MetricPoint>& points) {
  for (const v1::MetricPoint& p : points) {
    if (p.key().empty() || p.key().size() > 200) {
      return absl::InvalidArgumentError("points.key: must be 1 to 200 characters");
    }
    if (!std::isfinite(p.value())) {
      return absl::InvalidArgumentError(
          absl::StrCat("points.value: ", p.key(), " at step ", p.step(), " is not finite"));
    }
  }
  return db_->Transaction([&]() -> absl::StatusOr<int> {
    STITCHLAB_RETURN_IF_ERROR(HeldJob(job_id, token).status());
    return storage::MetricStore(db_).Append(job_id, points);
  });
}

absl::StatusOr<int> Scheduler::SaveCheckpoint(const std::string& job_id, uint64_t token,
                                              int64_t step, const std::string& digest) {
  if (step < 0) {
    return absl::InvalidArgumentError(absl::StrCat("step: must be >= 0, got ", step));
  }
  return db_->Transaction([&]() -> absl::StatusOr<int> {
    STITCHLAB_ASSIGN_OR_RETURN(v1::Job job, HeldJob(job_id, token));
    STITCHLAB_ASSIGN_OR_RETURN(auto info, storage::BlobStore(db_).Info(digest));
    if (!info)
      return absl::InvalidArgumentError(absl::StrCat("digest: blob ", digest, " not stored"));
    const int keep = KeepCheckpoints(job, options_.default_keep_checkpoints);
    STITCHLAB_RETURN_IF_ERROR(
        storage::JobStore(db_).AddCheckpoint(job_id, step, digest, keep, SnapshotEvery(job)));
    return keep;
  });
}

absl::Status Scheduler::PromoteChildren(const std::string& job_id) {
  storage::JobStore jobs(db_);
  STITCHLAB_ASSIGN_OR_RETURN(std::vector<std::string> children, jobs.ChildIds(job_id));
  for (const std::string& child_id : children) {
    STITCHLAB_ASSIGN_OR_RETURN(v1::Job child, jobs.Get(child_id));
    if (child.state() != v1::JOB_STATE_PENDING) continue;
    STITCHLAB_ASSIGN_OR_RETURN(v1::JobState state, InitialState(child));
    if (state == v1::JOB_STATE_READY) {
      STITCHLAB_RETURN_IF_ERROR(Transition(child, state, "parents succeeded"));
    }
  }
  return absl::OkStatus();
}

absl::Status Scheduler::CompleteInTransaction(const std::string& job_id, uint64_t token,
                                              const std::map<std::string, std::string>& outputs,
                                              const v1::JobResult& result) {
  for (const auto& [name, value] : result.values()) {
    if (!std::isfinite(value)) {
      return absl::InvalidArgumentError(absl::StrCat("result.values: ", name, " is not finite"));
    }
  }
  STITCHLAB_ASSIGN_OR_RETURN(v1::Job job, HeldJob(job_id, token));
  storage::BlobStore blobs(db_);
  std::map<std::string, std::string> published = outputs;
  if (SnapshotEvery(job) > 0) {
    // Snapshots saved along the run, by this attempt or one it resumed from.
    STITCHLAB_ASSIGN_OR_RETURN(auto checkpoints, storage::JobStore(db_).Checkpoints(job_id));
    for (const auto& [step, digest] : checkpoints) {
      if (IsSnapshotStep(job.spec().train().train(), step)) {
        published.emplace(SnapshotOutput(step), digest);
      }
    }
  }
  for (const auto& [name, digest] : published) {
    if (name.empty()) return absl::InvalidArgumentError("outputs: empty output name");
    STITCHLAB_ASSIGN_OR_RETURN(auto info, blobs.Info(digest));
    if (!info) {
      return absl::InvalidArgumentError(
          absl::StrCat("outputs.", name, ": blob ", digest, " was never uploaded"));
    }
  }
  STITCHLAB_RETURN_IF_ERROR(storage::JobStore(db_).SetOutputs(job_id, published));
  STITCHLAB_RETURN_IF_ERROR(storage::ResultStore(db_).Put(job_id, result, clock_->NowMs()));
  job.mutable_lease()->set_expires_unix_ms(0);
  // A succeeded job did all its steps; its last heartbeat may predate the final ones.
  if (job.progress().total_steps() > 0) {
    job.mutable_progress()->set_step(job.progress().total_steps());
    job.mutable_progress()->set_eta_seconds(0);
  }
  STITCHLAB_RETURN_IF_ERROR(Transition(job, v1::JOB_STATE_SUCCEEDED,
                                       absl::StrCat("completed by ", job.lease().worker_id())));
  STITCHLAB_RETURN_IF_ERROR(
      storage::WorkerStore(db_).Touch(job.lease().worker_id(), clock_->NowMs(), "", 1));
  return PromoteChildren(job_id);
}

absl::Status Scheduler::Complete(const std::string& job_id, uint64_t token,
                                 const std::map<std::string, std::string>& outputs,
                                 const v1::JobResult& result) {
  absl::Status status =
      db_->Transaction([&] { return CompleteInTransaction(job_id, token, outputs, result); });
  if (status.ok()) NotifyChange();
  return status;
}

absl::StatusOr<std::optional<v1::LeasedJob>> Scheduler::CompleteAndLease(
    const std::string& job_id, uint64_t token, const std::map<std::string, std::string>& outputs,
    const v1::JobResult& result, const std::string& worker_id,
    const std::vector<v1::JobKind>& kinds) {
  // One transaction (one commit) for both halves; the lease half runs under a savepoint so that
  // its failure leaves the completion standing.
  auto next = db_->Transaction([&]() -> absl::StatusOr<std::optional<v1::LeasedJob>> {
    STITCHLAB_RETURN_IF_ERROR(CompleteInTransaction(job_id, token, outputs, result));
    STITCHLAB_RETURN_IF_ERROR(db_->Exec("SAVEPOINT lease_next"));
    absl::StatusOr<std::optional<v1::LeasedJob>> leased = LeaseInTransaction(worker_id, kinds);
    if (!leased.ok()) {
      STITCHLAB_RETURN_IF_ERROR(db_->Exec("ROLLBACK TO lease_next"));
      leased = std::nullopt;
    }
    STITCHLAB_RETURN_IF_ERROR(db_->Exec("RELEASE lease_next"));
    return leased;
  });
  if (next.ok()) NotifyChange();
  return next;
}

absl::Status Scheduler::MarkDescendants(const std::string& job_id, v1::JobState to,
                                        const std::string& detail, int* count) {
  storage::JobStore jobs(db_);
  STITCHLAB_ASSIGN_OR_RETURN(std::vector<std::string> children, jobs.ChildIds(job_id));
  for (const std::string& child_id : children) {
    STITCHLAB_ASSIGN_OR_RETURN(v1::Job child, jobs.Get(child_id));
    if (IsFinalState(child.state())) continue;
    child.set_error(detail);
    STITCHLAB_RETURN_IF_ERROR(Transition(child, to, detail));
    ++*count;
    STITCHLAB_RETURN_IF_ERROR(MarkDescendants(child_id, to, detail, count));
  }
  return absl::OkStatus();
}

uint64_t Scheduler::ChangeVersion() {
  absl::MutexLock lock(&change_mu_);
  return change_version_;
}

uint64_t Scheduler::WaitForChange(uint64_t seen, absl::Duration timeout) {
  absl::MutexLock lock(&change_mu_);
  const absl::Time deadline = absl::Now() + timeout;
  while (change_version_ == seen) {
    if (change_cv_.WaitWithDeadline(&change_mu_, deadline)) break;
  }
  return change_version_;
}

void Scheduler::NotifyChange() {
  absl::MutexLock lock(&change_mu_);
  ++change_version_;
  change_cv_.SignalAll();
}

}  // namespace stitchlab::server
