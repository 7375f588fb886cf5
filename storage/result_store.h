#pragma once

#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "stitchlab/v1/job.pb.h"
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

 private:
  Database* db_;
};

}  // namespace stitchlab::storage
