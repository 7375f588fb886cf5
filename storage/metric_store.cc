#include "storage/metric_store.h"

#include "common/status_macros.h"

namespace stitchlab::storage {

absl::StatusOr<int> MetricStore::Append(const std::string& job_id,
                                        const std::vector<v1::MetricPoint>& points) {
  int stored = 0;
  for (const v1::MetricPoint& point : points) {
    STITCHLAB_RETURN_IF_ERROR(
        db_->Prepare("INSERT OR IGNORE INTO metrics (job_id, key, step, value) VALUES (?,?,?,?)")
            .Bind(1, job_id)
            .Bind(2, point.key())
            .Bind(3, point.step())
            .Bind(4, point.value())
            .Run());
    stored += sqlite3_changes(db_->handle());
  }
  return stored;
}

absl::StatusOr<std::vector<v1::MetricPoint>> MetricStore::Series(const std::string& job_id,
                                                                 const std::string& key) {
  Statement query = db_->Prepare(
      "SELECT key, step, value FROM metrics WHERE job_id=? AND (?='' OR key=?) ORDER BY key, step");
  query.Bind(1, job_id).Bind(2, key).Bind(3, key);
  std::vector<v1::MetricPoint> points;
  for (;;) {
    STITCHLAB_ASSIGN_OR_RETURN(bool more, query.Step());
    if (!more) break;
    v1::MetricPoint& point = points.emplace_back();
    point.set_key(query.Text(0));
    point.set_step(query.Int(1));
    point.set_value(query.Real(2));
  }
  return points;
}

absl::StatusOr<std::vector<std::string>> MetricStore::Keys(const std::string& job_id) {
  Statement query = db_->Prepare("SELECT DISTINCT key FROM metrics WHERE job_id=? ORDER BY key");
  query.Bind(1, job_id);
  return query.TextColumn();
}

}  // namespace stitchlab::storage
