#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "server/catalog.h"
#include "server/scheduler.h"
#include "stitchlab/v1/service.pb.h"

namespace stitchlab::server {

// What the dashboard's pages read of a sweep, and of the sweep list, kept until the scheduler's
// change version moves (server/scheduler.h: every state change, heartbeat and completion bumps
// it). Browsing an idle coordinator answers from memory; a change recomputes once, however many
// pages and event streams are open. Only entries of the current version are kept (so however
// many spellings of a sweep's id are asked for, they go at the next change). Thread-safe;
// entries are immutable once published, but for their memo of sort orders.
class DashboardCache {
 public:
  struct Sweep {
    v1::SweepStatus status;
    std::vector<v1::ResultRow> rows;  // Catalog::Results, in trial order
    // Sort orders of `rows` computed so far (Order), by column and direction.
    mutable absl::Mutex orders_mu;
    mutable std::map<std::pair<std::string, bool>, std::shared_ptr<const std::vector<int>>> orders
        ABSL_GUARDED_BY(orders_mu);
  };
  struct SweepList {
    v1::ListSweepsResponse sweeps;
    std::vector<double> etas;  // per sweep, as SweepStatus::eta_seconds
  };

  // Both must outlive the cache.
  DashboardCache(Catalog* catalog, Scheduler* scheduler)
      : catalog_(catalog), scheduler_(scheduler) {}

  absl::StatusOr<std::shared_ptr<const Sweep>> GetSweep(const std::string& sweep_ref);
  absl::StatusOr<std::shared_ptr<const SweepList>> GetSweeps();
  // Indices into `sweep.rows` in the order of column `key` (OrderRows: numbers numerically,
  // rows lacking it last), computed once per sweep state and kept with it.
  static std::shared_ptr<const std::vector<int>> Order(const Sweep& sweep, const std::string& key,
                                                       bool descending);

 private:
  Catalog* catalog_;
  Scheduler* scheduler_;
  absl::Mutex mu_;
  std::map<std::string, std::pair<uint64_t, std::shared_ptr<const Sweep>>> sweeps_
      ABSL_GUARDED_BY(mu_);
  std::pair<uint64_t, std::shared_ptr<const SweepList>> list_ ABSL_GUARDED_BY(mu_);
};

}  // namespace stitchlab::server
