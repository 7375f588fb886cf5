#pragma once

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "stitchlab/v1/sweep.pb.h"
#include "storage/database.h"

namespace stitchlab::storage {

// Sweeps, their trials, and which job serves each stage of a trial. A job may serve stages of
// many trials and sweeps (deduplication). Call inside Database::Read() or Transaction().
class SweepStore {
 public:
  explicit SweepStore(Database* db) : db_(db) {}

  absl::StatusOr<int64_t> InsertSweep(const v1::SweepSpec& spec, int64_t now_ms);
  absl::StatusOr<int64_t> InsertTrial(int64_t sweep_id, const v1::TrialSpec& trial);
  absl::Status LinkStage(int64_t trial_id, const std::string& stage, const std::string& job_id);
  absl::Status SetCancelled(int64_t sweep_id);

  // `ref` is a numeric id or a name (the newest sweep of that name).
  absl::StatusOr<int64_t> Resolve(const std::string& ref);
  // For each job kind among a sweep's jobs (ascending): how many wait (pending or ready), how
  // many succeeded, and the mean run time (lease to success) of those.
  struct KindRunTimes {
    int kind = 0;
    int64_t waiting = 0;
    int64_t succeeded = 0;
    double mean_ms = 0;
  };
  // The sweep with its job counts by state and, if `run_times` is given, its run times by kind,
  // both from one pass over its jobs.
  absl::StatusOr<v1::Sweep> Get(int64_t sweep_id, std::vector<KindRunTimes>* run_times = nullptr);
  // The SweepSpec stored at submission.
  absl::StatusOr<v1::SweepSpec> Spec(int64_t sweep_id);
  absl::StatusOr<std::vector<int64_t>> Newest(int limit);
  absl::StatusOr<std::vector<v1::Trial>> Trials(int64_t sweep_id);
  absl::StatusOr<std::vector<std::string>> JobIds(int64_t sweep_id);
  // Ids of the sweep's jobs in `state`, oldest first, at most `limit`. Leased jobs are found
  // through the queue's index of leases, so listing them costs nothing at any sweep size.
  absl::StatusOr<std::vector<std::string>> JobIdsInState(int64_t sweep_id, v1::JobState state,
                                                         int limit);
  // True if a sweep other than `sweep_id`, and not cancelled, uses the job.
  absl::StatusOr<bool> UsedElsewhere(const std::string& job_id, int64_t sweep_id);

 private:
  Database* db_;
};

}  // namespace stitchlab::storage
