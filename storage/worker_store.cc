#include "storage/worker_store.h"

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"

namespace stitchlab::storage {

absl::StatusOr<std::string> WorkerStore::Register(const v1::RegisterRequest& request,
                                                  int64_t now_ms) {
  Statement next =
      db_->Prepare("UPDATE meta SET value = value + 1 WHERE key='next_worker' RETURNING value - 1");
  STITCHLAB_ASSIGN_OR_RETURN(bool found, next.Step());
  if (!found) return absl::DataLossError("meta.next_worker missing");
  const std::string id = absl::StrCat("w-", next.Int(0));
  STITCHLAB_RETURN_IF_ERROR(
      db_->Prepare("INSERT INTO workers (id, name, host, threads, registered_ms, last_seen_ms) "
                   "VALUES (?,?,?,?,?,?)")
          .Bind(1, id)
          .Bind(2, request.name())
          .Bind(3, request.host())
          .Bind(4, int64_t{request.threads()})
          .Bind(5, now_ms)
          .Bind(6, now_ms)
          .Run());
  return id;
}

absl::Status WorkerStore::Touch(const std::string& id, int64_t now_ms,
                                const std::string& current_job, int jobs_finished) {
  STITCHLAB_RETURN_IF_ERROR(
      db_->Prepare("UPDATE workers SET last_seen_ms=?, current_job=?, jobs_done=jobs_done+? "
                   "WHERE id=?")
          .Bind(1, now_ms)
          .Bind(2, current_job)
          .Bind(3, int64_t{jobs_finished})
          .Bind(4, id)
          .Run());
  if (sqlite3_changes(db_->handle()) == 0) {
    return absl::NotFoundError(absl::StrCat("worker_id: '", id, "' is not registered"));
  }
  return absl::OkStatus();
}

absl::Status WorkerStore::TouchIdle(const std::string& id, int64_t now_ms, int64_t interval_ms) {
  Statement query = db_->Prepare("SELECT last_seen_ms FROM workers WHERE id=?");
  query.Bind(1, id);
  STITCHLAB_ASSIGN_OR_RETURN(bool found, query.Step());
  if (!found) return absl::NotFoundError(absl::StrCat("worker_id: '", id, "' is not registered"));
  if (now_ms - query.Int(0) < interval_ms) return absl::OkStatus();
  return Touch(id, now_ms, "");
}

absl::StatusOr<std::vector<v1::WorkerInfo>> WorkerStore::List() {
  Statement query = db_->Prepare(
      "SELECT id, name, host, threads, registered_ms, last_seen_ms, current_job, jobs_done "
      "FROM workers ORDER BY registered_ms, id");
  std::vector<v1::WorkerInfo> workers;
  for (;;) {
    STITCHLAB_ASSIGN_OR_RETURN(bool more, query.Step());
    if (!more) break;
    v1::WorkerInfo& w = workers.emplace_back();
    w.set_id(query.Text(0));
    w.set_name(query.Text(1));
    w.set_host(query.Text(2));
    w.set_threads(static_cast<int32_t>(query.Int(3)));
    w.set_registered_unix_ms(query.Int(4));
    w.set_last_seen_unix_ms(query.Int(5));
    w.set_current_job(query.Text(6));
    w.set_jobs_done(static_cast<int32_t>(query.Int(7)));
  }
  return workers;
}

}  // namespace stitchlab::storage
