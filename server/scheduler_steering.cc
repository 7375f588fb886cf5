// The user's levers on the job graph: cancelling jobs and sweeps, retrying failed jobs. Part of
// Scheduler (scheduler.h); the worker-driven transitions live in scheduler.cc.
#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "proto/names.h"
#include "server/scheduler.h"
#include "storage/job_store.h"
#include "storage/sweep_store.h"

namespace stitchlab::server {

absl::StatusOr<int> Scheduler::CancelJob(const std::string& job_id) {
  auto cancelled = db_->Transaction([&]() -> absl::StatusOr<int> {
    storage::JobStore jobs(db_);
    STITCHLAB_ASSIGN_OR_RETURN(const std::string id, jobs.Resolve(job_id));
    STITCHLAB_ASSIGN_OR_RETURN(v1::Job job, jobs.Get(id));
    if (IsFinalState(job.state())) return 0;
    STITCHLAB_RETURN_IF_ERROR(Transition(job, v1::JOB_STATE_CANCELLED, "cancelled by user"));
    int count = 1;
    STITCHLAB_RETURN_IF_ERROR(MarkDescendants(id, v1::JOB_STATE_CANCELLED,
                                              absl::StrCat("parent ", id, " cancelled"), &count));
    return count;
  });
  if (cancelled.ok()) NotifyChange();
  return cancelled;
}

absl::StatusOr<int> Scheduler::CancelSweep(const std::string& sweep_ref) {
  auto cancelled = db_->Transaction([&]() -> absl::StatusOr<int> {
    storage::SweepStore sweeps(db_);
    storage::JobStore jobs(db_);
    STITCHLAB_ASSIGN_OR_RETURN(const int64_t sweep_id, sweeps.Resolve(sweep_ref));
    STITCHLAB_RETURN_IF_ERROR(sweeps.SetCancelled(sweep_id));
    STITCHLAB_ASSIGN_OR_RETURN(std::vector<std::string> ids, sweeps.JobIds(sweep_id));
    int count = 0;
    for (const std::string& id : ids) {
      STITCHLAB_ASSIGN_OR_RETURN(v1::Job job, jobs.Get(id));
      if (IsFinalState(job.state())) continue;
      STITCHLAB_ASSIGN_OR_RETURN(bool shared, sweeps.UsedElsewhere(id, sweep_id));
      if (shared) continue;  // Another live sweep still needs this work.
      STITCHLAB_RETURN_IF_ERROR(
          Transition(job, v1::JOB_STATE_CANCELLED, absl::StrCat("sweep ", sweep_id, " cancelled")));
      ++count;
    }
    return count;
  });
  if (cancelled.ok()) NotifyChange();
  return cancelled;
}

absl::StatusOr<int> Scheduler::SetSweepPriority(const std::string& sweep_ref, int priority) {
  if (priority < -1000 || priority > 1000) {
    return absl::InvalidArgumentError(
        absl::StrCat("priority: must be in [-1000, 1000], got ", priority));
  }
  auto updated = db_->Transaction([&]() -> absl::StatusOr<int> {
    storage::SweepStore sweeps(db_);
    storage::JobStore jobs(db_);
    STITCHLAB_ASSIGN_OR_RETURN(const int64_t sweep_id, sweeps.Resolve(sweep_ref));
    STITCHLAB_ASSIGN_OR_RETURN(std::vector<std::string> ids, sweeps.JobIds(sweep_id));
    int count = 0;
    for (const std::string& id : ids) {
      STITCHLAB_ASSIGN_OR_RETURN(v1::Job job, jobs.Get(id));
      if (job.state() != v1::JOB_STATE_PENDING && job.state() != v1::JOB_STATE_READY) continue;
      if (job.priority() == priority) continue;
      job.set_priority(priority);
      STITCHLAB_RETURN_IF_ERROR(jobs.Update(job));
      ++count;
    }
    return count;
  });
  if (updated.ok()) NotifyChange();
  return updated;
}

absl::StatusOr<Scheduler::RetryOutcome> Scheduler::Retry(const std::string& job_id) {
  auto outcome = db_->Transaction([&]() -> absl::StatusOr<RetryOutcome> {
    storage::JobStore jobs(db_);
    STITCHLAB_ASSIGN_OR_RETURN(const std::string id, jobs.Resolve(job_id));
    STITCHLAB_ASSIGN_OR_RETURN(v1::Job job, jobs.Get(id));
    if (job.state() != v1::JOB_STATE_FAILED && job.state() != v1::JOB_STATE_CANCELLED) {
      return absl::FailedPreconditionError(absl::StrCat("job ", id, " is ", StateName(job.state()),
                                                        "; only failed or cancelled jobs retry"));
    }
    for (const std::string& parent_id : job.parent_ids()) {
      STITCHLAB_ASSIGN_OR_RETURN(v1::Job parent, jobs.Get(parent_id));
      if (parent.state() == v1::JOB_STATE_FAILED || parent.state() == v1::JOB_STATE_CANCELLED) {
        return absl::FailedPreconditionError(absl::StrCat("job ", id, ": parent ", parent_id,
                                                          " is ", StateName(parent.state()),
                                                          "; retry the parent instead"));
      }
    }
    RetryOutcome out;
    job.set_attempt(0);
    job.set_not_before_unix_ms(0);
    STITCHLAB_ASSIGN_OR_RETURN(v1::JobState state, InitialState(job));
    STITCHLAB_RETURN_IF_ERROR(Transition(job, state, "retried by user"));
    // Descendants that this job took down wait for it again.
    std::vector<std::string> frontier = {id};
    while (!frontier.empty()) {
      const std::string current = frontier.back();
      frontier.pop_back();
      STITCHLAB_ASSIGN_OR_RETURN(std::vector<std::string> children, jobs.ChildIds(current));
      for (const std::string& child_id : children) {
        STITCHLAB_ASSIGN_OR_RETURN(v1::Job child, jobs.Get(child_id));
        if (child.state() != v1::JOB_STATE_FAILED && child.state() != v1::JOB_STATE_CANCELLED) {
          continue;
        }
        child.set_attempt(0);
        child.set_not_before_unix_ms(0);
        STITCHLAB_RETURN_IF_ERROR(Transition(child, v1::JOB_STATE_PENDING, "parent retried"));
        ++out.descendants_reset;
        frontier.push_back(child_id);
      }
    }
    STITCHLAB_ASSIGN_OR_RETURN(out.job, jobs.Get(id));
    return out;
  });
  if (outcome.ok()) NotifyChange();
  return outcome;
}

}  // namespace stitchlab::server
