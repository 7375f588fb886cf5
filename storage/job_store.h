#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "stitchlab/v1/job.pb.h"
#include "storage/database.h"

namespace stitchlab::storage {

// The job graph: jobs, their parents, outputs and periodic checkpoints. Stateless over a
// Database; every method must run inside the caller's Database::Read() or Transaction().
class JobStore {
 public:
  explicit JobStore(Database* db) : db_(db) {}

  absl::Status Insert(const v1::Job& job);
  // Writes every mutable field of `job` (state, attempt, lease, error, progress, times).
  absl::Status Update(const v1::Job& job);
  absl::StatusOr<std::optional<v1::Job>> Find(const std::string& id);
  // The job's own row only: no parent ids, outputs or latest checkpoint. Enough to check a
  // lease and change state (Update writes only row fields), at a quarter of the queries.
  absl::StatusOr<v1::Job> GetRow(const std::string& id);
  absl::StatusOr<v1::Job> Get(const std::string& id);
  // Every job of a sweep, as Get() returns each, ordered by id: one query per table instead of
  // four per job, which is what a sweep-wide page needs at 100,000 jobs.
  absl::StatusOr<std::vector<v1::Job>> OfSweep(int64_t sweep_id);
  // The full id of the one job whose id starts with `prefix`.
  absl::StatusOr<std::string> Resolve(const std::string& prefix);

  // The ready job to lease next: highest priority, then oldest; only kinds in `kinds` (empty: any)
  // and only once its backoff (`not_before`) has passed.
  absl::StatusOr<std::optional<std::string>> NextReady(int64_t now_ms,
                                                       const std::vector<v1::JobKind>& kinds);
  absl::StatusOr<std::vector<std::string>> ExpiredLeases(int64_t now_ms);
  // When the next ready job's retry backoff ends (after `now_ms`), if any is backing off.
  absl::StatusOr<std::optional<int64_t>> NextBackoffEnd(int64_t now_ms);
  absl::StatusOr<std::vector<std::string>> ChildIds(const std::string& id);
  absl::StatusOr<std::vector<std::string>> WithState(v1::JobState state, int limit);

  absl::Status SetOutputs(const std::string& id, const std::map<std::string, std::string>& outputs);
  // Records a periodic checkpoint and drops all but the newest `keep` of the job, except those at
  // multiples of `snapshot_every` (when > 0), which are kept for good.
  absl::Status AddCheckpoint(const std::string& id, int64_t step, const std::string& digest,
                             int keep, int64_t snapshot_every = 0);
  // The job's checkpoints as (step, digest), in increasing step.
  absl::StatusOr<std::vector<std::pair<int64_t, std::string>>> Checkpoints(const std::string& id);

  // The largest lease token any job holds (0 if none): fencing tokens handed out after a
  // restart start above it.
  absl::StatusOr<uint64_t> MaxLeaseToken();

 private:
  absl::StatusOr<std::optional<v1::Job>> FindRow(const std::string& id);
  // Fills `job` from a row whose columns start at `first`, in kRowColumns' order.
  static absl::Status ParseRow(Statement& row, int first, v1::Job& job);

  Database* db_;
};

}  // namespace stitchlab::storage
