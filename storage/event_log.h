#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "stitchlab/v1/job.pb.h"
#include "storage/database.h"

namespace stitchlab::storage {

// Append-only log of job state changes, written in the same transaction as the change itself.
// A job's events are numbered 1, 2, ... (JobEvent.seq) in the order they happened.
// Call inside Database::Read() or Transaction().
class EventLog {
 public:
  explicit EventLog(Database* db) : db_(db) {}

  absl::Status Append(const v1::JobEvent& event);
  absl::StatusOr<std::vector<v1::JobEvent>> ForJob(const std::string& job_id);
  absl::StatusOr<int64_t> Count();

 private:
  Database* db_;
};

}  // namespace stitchlab::storage
