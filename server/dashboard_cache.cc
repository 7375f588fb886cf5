#include "server/dashboard_cache.h"

#include "absl/strings/str_cat.h"
#include "results/result_filter.h"

namespace stitchlab::server {

absl::StatusOr<std::shared_ptr<const DashboardCache::Sweep>> DashboardCache::GetSweep(
    const std::string& sweep_ref) {
  // Read the version first: a change after it is caught by the next request.
  const uint64_t version = scheduler_->ChangeVersion();
  {
    absl::MutexLock lock(&mu_);
    auto it = sweeps_.find(sweep_ref);
    if (it != sweeps_.end() && it->second.first == version) return it->second.second;
  }
  auto sweep = std::make_shared<Sweep>();
  absl::StatusOr<v1::SweepStatus> status = catalog_->Status(sweep_ref);
  if (!status.ok()) return status.status();
  sweep->status = *std::move(status);
  absl::StatusOr<v1::QueryResultsResponse> results =
      catalog_->Results(absl::StrCat(sweep->status.sweep().id()));
  if (!results.ok()) return results.status();
  sweep->rows.assign(std::make_move_iterator(results->mutable_rows()->begin()),
                     std::make_move_iterator(results->mutable_rows()->end()));
  absl::MutexLock lock(&mu_);
  for (auto it = sweeps_.begin(); it != sweeps_.end();) {
    it = it->second.first != version ? sweeps_.erase(it) : std::next(it);
  }
  sweeps_[sweep_ref] = {version, sweep};
  return sweep;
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

std::shared_ptr<const std::vector<int>> DashboardCache::Order(const Sweep& sweep,
                                                              const std::string& key,
                                                              bool descending) {
  absl::MutexLock lock(&sweep.orders_mu);
  auto& order = sweep.orders[{key, descending}];
  if (order == nullptr) {
    order = std::make_shared<const std::vector<int>>(
        RowOrder(sweep.rows, (descending ? "-" : "") + key));
  }
  return order;
}

}  // namespace stitchlab::server
