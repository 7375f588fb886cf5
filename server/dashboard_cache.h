#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "report/study_reader.h"
#include "server/catalog.h"
#include "server/dashboard_report.h"
#include "server/scheduler.h"
#include "stitchlab/v1/service.pb.h"

namespace stitchlab::server {

// What the dashboard's pages read of a sweep, and of the sweep list.
//
// Two layers, each recomputed only when what it shows can have changed:
// - A sweep's status (counts, ETA) and the sweep list, per change version of the scheduler
//   (server/scheduler.h: every state change, heartbeat and completion bumps it). Browsing an
//   idle coordinator answers from memory; a change recomputes once, however many pages and
//   event streams are open.
// - A sweep's results: its result rows and its report, per state of its finished jobs (the
//   succeeded/failed/cancelled counts). These cost seconds at 100,000 jobs, so once a sweep has
//   results they are refreshed off the request: a page that finds them behind the counts
//   answers at once with the ones it has, marked stale, and one background thread recomputes
//   them (once per sweep, however many requests ask). A sweep's first view finds none and
//   answers with its counts alone while they are computed, unless it asks to wait for them.
//
// Thread-safe; published entries are immutable, but for their memo of sort orders.
class DashboardCache {
 public:
  struct Results {
    std::string finished;             // the finished-job counts these were computed for
    std::vector<v1::ResultRow> rows;  // Catalog::Results, in trial order
    absl::StatusOr<std::shared_ptr<const SweepReport>> report;
    // Sort orders of `rows` computed so far (Order), by column and direction.
    mutable absl::Mutex orders_mu;
    mutable std::map<std::pair<std::string, bool>, std::shared_ptr<const std::vector<int>>> orders
        ABSL_GUARDED_BY(orders_mu);
  };
  struct Sweep {
    v1::SweepStatus status;
    std::shared_ptr<const Results> results;  // null until first computed
    bool stale = false;  // `results` are of fewer finished jobs than `status` counts
  };
  struct SweepList {
    v1::ListSweepsResponse sweeps;
    std::vector<double> etas;  // per sweep, as SweepStatus::eta_seconds
  };

  // All three must outlive the cache.
  DashboardCache(Catalog* catalog, Scheduler* scheduler, report::StudyReader* reader);
  ~DashboardCache();

  // `wait`: if the sweep has no results yet, compute them on this request (for a figure or
  // comparison, which has nothing to show without them).
  absl::StatusOr<std::shared_ptr<const Sweep>> GetSweep(const std::string& sweep_ref,
                                                        bool wait = false);
  absl::StatusOr<std::shared_ptr<const SweepList>> GetSweeps();
  // Indices into `results.rows` in the order of column `key` (OrderRows: numbers numerically,
  // rows lacking it last), computed once per Results and kept with it.
  static std::shared_ptr<const std::vector<int>> Order(const Results& results,
                                                       const std::string& key, bool descending);

 private:
  absl::StatusOr<std::shared_ptr<const Results>> ComputeResults(int64_t sweep_id,
                                                                const std::string& name,
                                                                const std::string& finished);
  void RefreshLoop();
  void QueueRefresh(int64_t sweep_id) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  Catalog* catalog_;
  Scheduler* scheduler_;
  report::StudyReader* reader_;
  absl::Mutex mu_;
  // By the spelling of the sweep's reference that was asked for; only the current version's.
  std::map<std::string, std::pair<uint64_t, std::shared_ptr<const Sweep>>> sweeps_
      ABSL_GUARDED_BY(mu_);
  std::map<int64_t, std::shared_ptr<const Results>> results_ ABSL_GUARDED_BY(mu_);
  std::deque<int64_t> refresh_queue_ ABSL_GUARDED_BY(mu_);
  std::set<int64_t> refreshing_ ABSL_GUARDED_BY(mu_);  // queued or being recomputed
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  std::pair<uint64_t, std::shared_ptr<const SweepList>> list_ ABSL_GUARDED_BY(mu_);
  std::thread refresher_;
};

// "succeeded/failed/cancelled": the state of a sweep's finished jobs, which its results follow.
std::string FinishedCounts(const v1::SweepCounts& counts);

}  // namespace stitchlab::server
