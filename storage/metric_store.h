#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "stitchlab/v1/job.pb.h"
#include "storage/database.h"

namespace stitchlab::storage {

// Metric series of jobs, keyed (job, key, step). A point already stored is kept, so a batch
// resent after a lost reply changes nothing. Call inside Database::Read() or Transaction().
class MetricStore {
 public:
  explicit MetricStore(Database* db) : db_(db) {}

  // Returns how many points were new.
  absl::StatusOr<int> Append(const std::string& job_id, const std::vector<v1::MetricPoint>& points);
  // Points of `key` (empty: every key), ordered by key then step.
  absl::StatusOr<std::vector<v1::MetricPoint>> Series(const std::string& job_id,
                                                      const std::string& key);
  absl::StatusOr<std::vector<std::string>> Keys(const std::string& job_id);

 private:
  Database* db_;
};

}  // namespace stitchlab::storage
