#pragma once

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "common/clock.h"
#include "storage/database.h"

namespace stitchlab::server {

// The coordinator's figures for operators, in the Prometheus text exposition format (0.0.4):
//   stitchlab_jobs{state,kind}                 gauge: the queue by state and kind
//   stitchlab_lease_expirations_total          counter: leases that ran out (worker lost)
//   stitchlab_job_retries_total{kind}          counter: failed attempts put back in the queue
//   stitchlab_job_failures_total{kind}         counter: jobs that ended FAILED
//   stitchlab_job_releases_total               counter: jobs handed back by draining workers
//   stitchlab_job_duration_seconds{kind}       histogram: first lease to success, per kind
//   stitchlab_workers{status="live"|"stale"}   gauge: by last contact within three leases
//   stitchlab_blob_bytes, stitchlab_blobs      gauges: the blob store
// Every figure is computed from the database at scrape time (the counters from the event log),
// so they survive coordinator restarts and agree with what `stitchlab status` shows.
class OperatorMetrics {
 public:
  // `db` and `clock` must outlive this object.
  OperatorMetrics(storage::Database* db, const Clock* clock, int64_t lease_ms)
      : db_(db), clock_(clock), lease_ms_(lease_ms) {}

  absl::StatusOr<std::string> Render();

 private:
  storage::Database* db_;
  const Clock* clock_;
  int64_t lease_ms_;
};

}  // namespace stitchlab::server
