#include "server/catalog.h"

#include <algorithm>

#include "common/status_macros.h"
#include "storage/event_log.h"
#include "storage/job_store.h"
#include "storage/metric_store.h"
#include "storage/result_store.h"
#include "storage/sweep_store.h"
#include "storage/worker_store.h"

namespace stitchlab::server {

absl::StatusOr<v1::ListSweepsResponse> Catalog::ListSweeps(int limit) {
  return db_->Read([&]() -> absl::StatusOr<v1::ListSweepsResponse> {
    storage::SweepStore sweeps(db_);
    STITCHLAB_ASSIGN_OR_RETURN(std::vector<int64_t> ids, sweeps.Newest(limit > 0 ? limit : 50));
    v1::ListSweepsResponse response;
    for (int64_t id : ids) {
      STITCHLAB_ASSIGN_OR_RETURN(*response.add_sweeps(), sweeps.Get(id));
    }
    return response;
  });
}

absl::StatusOr<v1::SweepStatus> Catalog::Status(const std::string& sweep_ref) {
  // Aggregates in SQL: a watcher polls this often, and a sweep may hold thousands of jobs.
  constexpr int kMaxListed = 50;
  return db_->Read([&]() -> absl::StatusOr<v1::SweepStatus> {
    storage::SweepStore sweeps(db_);
    storage::JobStore jobs(db_);
    STITCHLAB_ASSIGN_OR_RETURN(const int64_t id, sweeps.Resolve(sweep_ref));
    v1::SweepStatus status;
    std::vector<storage::SweepStore::KindRunTimes> kinds;
    STITCHLAB_ASSIGN_OR_RETURN(*status.mutable_sweep(), sweeps.Get(id, &kinds));
    const v1::SweepCounts& counts = status.sweep().counts();
    double longest_eta = 0;
    if (counts.leased() > 0) {
      STITCHLAB_ASSIGN_OR_RETURN(auto leased,
                                 sweeps.JobIdsInState(id, v1::JOB_STATE_LEASED, kMaxListed));
      for (const std::string& job_id : leased) {
        STITCHLAB_ASSIGN_OR_RETURN(v1::Job job, jobs.GetRow(job_id));
        longest_eta = std::max(longest_eta, job.progress().eta_seconds());
        *status.add_active_jobs() = std::move(job);
      }
    }
    if (counts.failed() > 0) {
      STITCHLAB_ASSIGN_OR_RETURN(auto failed,
                                 sweeps.JobIdsInState(id, v1::JOB_STATE_FAILED, kMaxListed));
      for (const std::string& job_id : failed) {
        STITCHLAB_ASSIGN_OR_RETURN(*status.add_failed_jobs(), jobs.GetRow(job_id));
      }
    }
    // ETA: the slowest running job's own estimate, plus the waiting jobs, each at the mean run
    // time of the finished jobs of its kind (a train job takes minutes where a sample job takes
    // seconds; of all finished jobs while none of its kind has finished), spread over the jobs
    // running now.
    double finished_ms = 0;
    int64_t finished = 0;
    for (const auto& kind : kinds) {
      finished_ms += kind.mean_ms * static_cast<double>(kind.succeeded);
      finished += kind.succeeded;
    }
    double waiting_ms = 0;
    if (finished > 0) {
      for (const auto& kind : kinds) {
        const double mean_ms =
            kind.succeeded > 0 ? kind.mean_ms : finished_ms / static_cast<double>(finished);
        waiting_ms += mean_ms * static_cast<double>(kind.waiting);
      }
    }
    const double eta = longest_eta + waiting_ms / 1000.0 / std::max(1, counts.leased());
    status.set_eta_seconds(eta);
    return status;
  });
}

absl::StatusOr<v1::SweepSpec> Catalog::Spec(const std::string& sweep_ref, bool trials) {
  return db_->Read([&]() -> absl::StatusOr<v1::SweepSpec> {
    storage::SweepStore sweeps(db_);
    STITCHLAB_ASSIGN_OR_RETURN(const int64_t id, sweeps.Resolve(sweep_ref));
    STITCHLAB_ASSIGN_OR_RETURN(v1::SweepSpec spec, sweeps.Spec(id));
    if (!trials) spec.clear_trials();
    return spec;
  });
}

absl::StatusOr<v1::ListJobsResponse> Catalog::ListJobs(const v1::ListJobsRequest& request) {
  return db_->Read([&]() -> absl::StatusOr<v1::ListJobsResponse> {
    storage::JobStore jobs(db_);
    const int limit = request.limit() > 0 ? request.limit() : 1000;
    v1::ListJobsResponse response;
    const auto keep = [&](v1::Job job) {
      if (request.state() == v1::JOB_STATE_UNSPECIFIED || job.state() == request.state()) {
        *response.add_jobs() = std::move(job);
      }
    };
    if (!request.sweep().ref().empty()) {
      STITCHLAB_ASSIGN_OR_RETURN(const int64_t sweep_id,
                                 storage::SweepStore(db_).Resolve(request.sweep().ref()));
      STITCHLAB_ASSIGN_OR_RETURN(std::vector<v1::Job> of_sweep, jobs.OfSweep(sweep_id));
      for (v1::Job& job : of_sweep) keep(std::move(job));
    } else {
      for (int s = v1::JOB_STATE_PENDING; s <= v1::JOB_STATE_CANCELLED; ++s) {
        if (request.state() != v1::JOB_STATE_UNSPECIFIED && request.state() != s) continue;
        STITCHLAB_ASSIGN_OR_RETURN(auto ids, jobs.WithState(static_cast<v1::JobState>(s), limit));
        for (const std::string& id : ids) {
          STITCHLAB_ASSIGN_OR_RETURN(v1::Job job, jobs.Get(id));
          keep(std::move(job));
        }
      }
    }
    std::sort(response.mutable_jobs()->begin(), response.mutable_jobs()->end(),
              [](const v1::Job& a, const v1::Job& b) {
                return a.created_unix_ms() != b.created_unix_ms()
                           ? a.created_unix_ms() < b.created_unix_ms()
                           : a.id() < b.id();
              });
    if (response.jobs_size() > limit) {
      response.mutable_jobs()->DeleteSubrange(limit, response.jobs_size() - limit);
    }
    return response;
  });
}

absl::StatusOr<v1::DescribeJobResponse> Catalog::Describe(const std::string& job_id) {
  return db_->Read([&]() -> absl::StatusOr<v1::DescribeJobResponse> {
    storage::JobStore jobs(db_);
    STITCHLAB_ASSIGN_OR_RETURN(const std::string id, jobs.Resolve(job_id));
    v1::DescribeJobResponse response;
    STITCHLAB_ASSIGN_OR_RETURN(*response.mutable_job(), jobs.Get(id));
    STITCHLAB_ASSIGN_OR_RETURN(auto events, storage::EventLog(db_).ForJob(id));
    for (auto& e : events) *response.add_events() = std::move(e);
    STITCHLAB_ASSIGN_OR_RETURN(auto keys, storage::MetricStore(db_).Keys(id));
    for (auto& k : keys) response.add_metric_keys(std::move(k));
    STITCHLAB_ASSIGN_OR_RETURN(auto result, storage::ResultStore(db_).Get(id));
    if (result) *response.mutable_result() = *std::move(result);
    return response;
  });
}

absl::StatusOr<v1::GetMetricsResponse> Catalog::Metrics(const std::string& job_id,
                                                        const std::string& key) {
  return db_->Read([&]() -> absl::StatusOr<v1::GetMetricsResponse> {
    STITCHLAB_ASSIGN_OR_RETURN(const std::string id, storage::JobStore(db_).Resolve(job_id));
    STITCHLAB_ASSIGN_OR_RETURN(auto points, storage::MetricStore(db_).Series(id, key));
    v1::GetMetricsResponse response;
    for (auto& p : points) *response.add_points() = std::move(p);
    return response;
  });
}

absl::StatusOr<v1::QueryResultsResponse> Catalog::Results(const std::string& sweep_ref) {
  return db_->Read([&]() -> absl::StatusOr<v1::QueryResultsResponse> {
    STITCHLAB_ASSIGN_OR_RETURN(const int64_t sweep_id, storage::SweepStore(db_).Resolve(sweep_ref));
    STITCHLAB_ASSIGN_OR_RETURN(std::vector<v1::ResultRow> rows,
                               storage::ResultStore(db_).RowsOfSweep(sweep_id));
    v1::QueryResultsResponse response;
    response.mutable_rows()->Reserve(static_cast<int>(rows.size()));
    for (v1::ResultRow& row : rows) *response.add_rows() = std::move(row);
    return response;
  });
}

absl::StatusOr<v1::ListWorkersResponse> Catalog::Workers() {
  return db_->Read([&]() -> absl::StatusOr<v1::ListWorkersResponse> {
    STITCHLAB_ASSIGN_OR_RETURN(auto workers, storage::WorkerStore(db_).List());
    v1::ListWorkersResponse response;
    for (auto& w : workers) *response.add_workers() = std::move(w);
    return response;
  });
}

}  // namespace stitchlab::server
