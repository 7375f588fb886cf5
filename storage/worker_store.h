#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "stitchlab/v1/service.pb.h"
#include "storage/database.h"

namespace stitchlab::storage {

// Registered workers and what they are doing. Call inside Database::Read() or Transaction().
class WorkerStore {
 public:
  explicit WorkerStore(Database* db) : db_(db) {}

  // Assigns a new id ("w-1", "w-2", ...); a restarted worker registers anew.
  absl::StatusOr<std::string> Register(const v1::RegisterRequest& request, int64_t now_ms);
  // Records that the worker was seen, what it runs now, and `jobs_finished` more jobs done.
  // NOT_FOUND for an id that never registered.
  absl::Status Touch(const std::string& id, int64_t now_ms, const std::string& current_job,
                     int jobs_finished = 0);
  // As Touch for an idle worker, but writes only when last_seen is older than `interval_ms`, so
  // idle polling does not become a stream of writes.
  absl::Status TouchIdle(const std::string& id, int64_t now_ms, int64_t interval_ms);
  absl::StatusOr<std::vector<v1::WorkerInfo>> List();

 private:
  Database* db_;
};

}  // namespace stitchlab::storage
