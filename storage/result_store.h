#pragma once

#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "stitchlab/v1/job.pb.h"
#include "stitchlab/v1/service.pb.h"
#include "storage/database.h"

namespace stitchlab::storage {

// One result row per job, written when the job succeeds. Call inside Database::Read() or
// Transaction().
class ResultStore {
 public:
  explicit ResultStore(Database* db) : db_(db) {}

  // ALREADY_EXISTS if the job has a result: results are never overwritten.
  absl::Status Put(const std::string& job_id, const v1::JobResult& result, int64_t now_ms);
  absl::StatusOr<std::optional<v1::JobResult>> Get(const std::string& job_id);
  absl::StatusOr<int64_t> Count();
  // The result table of a sweep in one query: a row per trial stage whose job has a result with
  // values, or has failed; trials in index order, stages in the order they were stored.
  absl::StatusOr<std::vector<v1::ResultRow>> RowsOfSweep(int64_t sweep_id);

 private:
  Database* db_;
};

}  // namespace stitchlab::storage
