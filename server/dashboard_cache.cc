#include "server/dashboard_cache.h"

#include <limits>

#include "absl/strings/str_cat.h"
#include "results/result_filter.h"

namespace stitchlab::server {

std::string FinishedCounts(const v1::SweepCounts& c) {
  return absl::StrCat(c.succeeded(), "/", c.failed(), "/", c.cancelled());
}

DashboardCache::DashboardCache(Catalog* catalog, Scheduler* scheduler, report::StudyReader* reader)
    : catalog_(catalog), scheduler_(scheduler), reader_(reader) {
  refresher_ = std::thread([this] { RefreshLoop(); });
}

DashboardCache::~DashboardCache() {
  {
    absl::MutexLock lock(&mu_);
    stopping_ = true;
  }
  refresher_.join();
}

absl::StatusOr<std::shared_ptr<const DashboardCache::Sweep>> DashboardCache::GetSweep(
    const std::string& sweep_ref, bool wait) {
  // Read the version first: a change after it is caught by the next request.
  const uint64_t version = scheduler_->ChangeVersion();
  {
    absl::MutexLock lock(&mu_);
    auto it = sweeps_.find(sweep_ref);
    if (it != sweeps_.end() && it->second.first == version &&
        (it->second.second->results != nullptr || !wait)) {
      return it->second.second;
    }
  }
  auto sweep = std::make_shared<Sweep>();
  absl::StatusOr<v1::SweepStatus> status = catalog_->Status(sweep_ref);
  if (!status.ok()) return status.status();
  sweep->status = *std::move(status);
  const v1::Sweep& s = sweep->status.sweep();
  const std::string finished = FinishedCounts(s.counts());
  {
    absl::MutexLock lock(&mu_);
    auto it = results_.find(s.id());
    if (it != results_.end()) sweep->results = it->second;
  }
  if (sweep->results == nullptr && wait) {
    absl::StatusOr<std::shared_ptr<const Results>> results =
        ComputeResults(s.id(), s.name(), finished);
    if (!results.ok()) return results.status();
    sweep->results = *results;
    absl::MutexLock lock(&mu_);
    results_.emplace(s.id(), *results);  // a refresh may have published newer ones meanwhile
  } else if (sweep->results == nullptr || sweep->results->finished != finished) {
    sweep->stale = sweep->results != nullptr;
    absl::MutexLock lock(&mu_);
    QueueRefresh(s.id());
  }
  absl::MutexLock lock(&mu_);
  for (auto it = sweeps_.begin(); it != sweeps_.end();) {
    it = it->second.first != version ? sweeps_.erase(it) : std::next(it);
  }
  // A refresh that published newer results since they were read above has already dropped this
  // sweep's entries; keeping this one would serve the older results until the next change.
  auto current = results_.find(s.id());
  if (current == results_.end() || current->second == sweep->results) {
    sweeps_[sweep_ref] = {version, sweep};
  }
  return sweep;
}

absl::StatusOr<std::shared_ptr<const DashboardCache::Results>> DashboardCache::ComputeResults(
    int64_t sweep_id, const std::string& name, const std::string& finished) {
  const std::string ref = absl::StrCat(sweep_id);
  absl::StatusOr<v1::QueryResultsResponse> queried = catalog_->Results(ref);
  if (!queried.ok()) return queried.status();
  v1::ListJobsRequest request;
  request.mutable_sweep()->set_ref(ref);
  request.set_limit(std::numeric_limits<int32_t>::max());
  absl::StatusOr<v1::ListJobsResponse> jobs = catalog_->ListJobs(request);
  if (!jobs.ok()) return jobs.status();
  auto results = std::make_shared<Results>();
  results->finished = finished;
  results->rows.assign(std::make_move_iterator(queried->mutable_rows()->begin()),
                       std::make_move_iterator(queried->mutable_rows()->end()));
  results->report = ComputeSweepReport(*reader_, sweep_id, name, results->rows, *jobs);
  return std::shared_ptr<const Results>(std::move(results));
}

void DashboardCache::QueueRefresh(int64_t sweep_id) {
  if (refreshing_.insert(sweep_id).second) refresh_queue_.push_back(sweep_id);
}

void DashboardCache::RefreshLoop() {
  for (;;) {
    int64_t sweep_id;
    {
      absl::MutexLock lock(&mu_);
      mu_.Await(absl::Condition(
          +[](DashboardCache* c) ABSL_EXCLUSIVE_LOCKS_REQUIRED(c->mu_) {
            return c->stopping_ || !c->refresh_queue_.empty();
          },
          this));
      if (stopping_) return;
      sweep_id = refresh_queue_.front();
      refresh_queue_.pop_front();
    }
    // The counts are read before the rows, so rows newer than them only cause one more refresh.
    absl::StatusOr<std::shared_ptr<const Results>> results;
    absl::StatusOr<v1::SweepStatus> status = catalog_->Status(absl::StrCat(sweep_id));
    if (status.ok()) {
      results = ComputeResults(sweep_id, status->sweep().name(),
                               FinishedCounts(status->sweep().counts()));
    }
    absl::MutexLock lock(&mu_);
    refreshing_.erase(sweep_id);
    if (!status.ok() || !results.ok()) continue;  // the next stale view asks again
    results_[sweep_id] = *results;
    for (auto it = sweeps_.begin(); it != sweeps_.end();) {
      it = it->second.second->status.sweep().id() == sweep_id ? sweeps_.erase(it) : std::next(it);
    }
  }
}

absl::StatusOr<std::shared_ptr<const DashboardCache::SweepList>> DashboardCache::GetSweeps() {
  const uint64_t version = scheduler_->ChangeVersion();
  {
    absl::MutexLock lock(&mu_);
    if (list_.second != nullptr && list_.first == version) return list_.second;
  }
  auto list = std::make_shared<SweepList>();
  absl::StatusOr<v1::ListSweepsResponse> sweeps = catalog_->ListSweeps(0);
  if (!sweeps.ok()) return sweeps.status();
  list->sweeps = *std::move(sweeps);
  for (const v1::Sweep& s : list->sweeps.sweeps()) {
    // Only a sweep with work left has an ETA; a finished one needs no second aggregate.
    const v1::SweepCounts& c = s.counts();
    double eta = 0;
    if (c.pending() + c.ready() + c.leased() > 0) {
      absl::StatusOr<v1::SweepStatus> status = catalog_->Status(absl::StrCat(s.id()));
      if (status.ok()) eta = status->eta_seconds();
    }
    list->etas.push_back(eta);
  }
  absl::MutexLock lock(&mu_);
  list_ = {version, list};
  return list;
}

std::shared_ptr<const std::vector<int>> DashboardCache::Order(const Results& results,
                                                              const std::string& key,
                                                              bool descending) {
  absl::MutexLock lock(&results.orders_mu);
  auto& order = results.orders[{key, descending}];
  if (order == nullptr) {
    order = std::make_shared<const std::vector<int>>(
        RowOrder(results.rows, (descending ? "-" : "") + key));
  }
  return order;
}

}  // namespace stitchlab::server
