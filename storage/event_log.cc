#include "storage/event_log.h"

#include "common/status_macros.h"

namespace stitchlab::storage {

absl::Status EventLog::Append(const v1::JobEvent& event) {
  // seq numbers the job's events from 1, read off the same B-tree page the row goes to.
  return db_
      ->Prepare(
          "INSERT INTO events (ts_ms, job_id, from_state, to_state, attempt, detail, "
          "seq) SELECT ?1, ?2, ?3, ?4, ?5, ?6, COALESCE(MAX(seq), 0) + 1 FROM events "
          "WHERE job_id = ?2")
      .Bind(1, event.unix_ms())
      .Bind(2, event.job_id())
      .Bind(3, int64_t{event.from_state()})
      .Bind(4, int64_t{event.to_state()})
      .Bind(5, int64_t{event.attempt()})
      .Bind(6, event.detail())
      .Run();
}

absl::StatusOr<std::vector<v1::JobEvent>> EventLog::ForJob(const std::string& job_id) {
  Statement query = db_->Prepare(
      "SELECT seq, ts_ms, from_state, to_state, attempt, detail FROM events WHERE job_id=? "
      "ORDER BY seq");
  query.Bind(1, job_id);
  std::vector<v1::JobEvent> events;
  for (;;) {
    STITCHLAB_ASSIGN_OR_RETURN(bool more, query.Step());
    if (!more) break;
    v1::JobEvent& e = events.emplace_back();
    e.set_seq(query.Int(0));
    e.set_unix_ms(query.Int(1));
    e.set_job_id(job_id);
    e.set_from_state(static_cast<v1::JobState>(query.Int(2)));
    e.set_to_state(static_cast<v1::JobState>(query.Int(3)));
    e.set_attempt(static_cast<int32_t>(query.Int(4)));
    e.set_detail(query.Text(5));
  }
  return events;
}

absl::StatusOr<int64_t> EventLog::Count() {
  Statement query = db_->Prepare("SELECT COUNT(*) FROM events");
  STITCHLAB_RETURN_IF_ERROR(query.Step().status());
  return query.Int(0);
}

}  // namespace stitchlab::storage
