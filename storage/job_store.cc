#include "storage/job_store.h"

#include <functional>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"

namespace stitchlab::storage {

absl::Status JobStore::Insert(const v1::Job& job) {
  STITCHLAB_RETURN_IF_ERROR(
      db_->Prepare("INSERT INTO jobs (id, kind, spec, state, priority, attempt, max_attempts, "
                   "not_before_ms, created_ms, updated_ms) VALUES (?,?,?,?,?,?,?,?,?,?)")
          .Bind(1, job.id())
          .Bind(2, int64_t{job.kind()})
          .BindBlob(3, job.spec().SerializeAsString())
          .Bind(4, int64_t{job.state()})
          .Bind(5, int64_t{job.priority()})
          .Bind(6, int64_t{job.attempt()})
          .Bind(7, int64_t{job.max_attempts()})
          .Bind(8, job.not_before_unix_ms())
          .Bind(9, job.created_unix_ms())
          .Bind(10, job.updated_unix_ms())
          .Run());
  for (const std::string& parent : job.parent_ids()) {
    STITCHLAB_RETURN_IF_ERROR(db_->Prepare("INSERT INTO job_deps (job_id, parent_id) VALUES (?, ?)")
                                  .Bind(1, job.id())
                                  .Bind(2, parent)
                                  .Run());
  }
  return absl::OkStatus();
}

absl::Status JobStore::Update(const v1::Job& job) {
  return db_
      ->Prepare(
          "UPDATE jobs SET state=?, priority=?, attempt=?, max_attempts=?, "
          "not_before_ms=?, worker_id=?, lease_token=?, lease_expires_ms=?, error=?, "
          "progress=?, updated_ms=?, started_ms=? WHERE id=?")
      .Bind(1, int64_t{job.state()})
      .Bind(2, int64_t{job.priority()})
      .Bind(3, int64_t{job.attempt()})
      .Bind(4, int64_t{job.max_attempts()})
      .Bind(5, job.not_before_unix_ms())
      .Bind(6, job.lease().worker_id())
      .Bind(7, static_cast<int64_t>(job.lease().token()))
      .Bind(8, job.lease().expires_unix_ms())
      .Bind(9, job.error())
      .BindBlob(10, job.progress().SerializeAsString())
      .Bind(11, job.updated_unix_ms())
      .Bind(12, job.started_unix_ms())
      .Bind(13, job.id())
      .Run();
}

absl::StatusOr<v1::Job> JobStore::GetRow(const std::string& id) {
  STITCHLAB_ASSIGN_OR_RETURN(std::optional<v1::Job> job, FindRow(id));
  if (!job) return absl::NotFoundError(absl::StrCat("job ", id, " not found"));
  return *std::move(job);
}

namespace {

// The jobs table's columns that ParseRow reads, in its order.
constexpr char kRowColumns[] =
    "kind, spec, state, priority, attempt, max_attempts, not_before_ms, worker_id, lease_token, "
    "lease_expires_ms, error, progress, created_ms, updated_ms, started_ms";

// The ids of one sweep's jobs, as a subquery on its one parameter.
constexpr char kJobsOfSweep[] =
    "SELECT tj.job_id FROM trial_jobs tj JOIN trials t ON t.id = tj.trial_id WHERE t.sweep_id=?";

}  // namespace

absl::Status JobStore::ParseRow(Statement& row, int first, v1::Job& job) {
  const auto column = [first](int i) { return first + i; };
  job.set_kind(static_cast<v1::JobKind>(row.Int(column(0))));
  if (!job.mutable_spec()->ParseFromString(row.Blob(column(1)))) {
    return absl::DataLossError(absl::StrCat("job ", job.id(), ": stored spec does not parse"));
  }
  job.set_state(static_cast<v1::JobState>(row.Int(column(2))));
  job.set_priority(static_cast<int32_t>(row.Int(column(3))));
  job.set_attempt(static_cast<int32_t>(row.Int(column(4))));
  job.set_max_attempts(static_cast<int32_t>(row.Int(column(5))));
  job.set_not_before_unix_ms(row.Int(column(6)));
  if (job.state() == v1::JOB_STATE_LEASED || row.Int(column(8)) != 0) {
    job.mutable_lease()->set_worker_id(row.Text(column(7)));
    job.mutable_lease()->set_token(static_cast<uint64_t>(row.Int(column(8))));
    job.mutable_lease()->set_expires_unix_ms(row.Int(column(9)));
  }
  job.set_error(row.Text(column(10)));
  job.mutable_progress()->ParseFromString(row.Blob(column(11)));
  job.set_created_unix_ms(row.Int(column(12)));
  job.set_updated_unix_ms(row.Int(column(13)));
  job.set_started_unix_ms(row.Int(column(14)));
  return absl::OkStatus();
}

absl::StatusOr<std::optional<v1::Job>> JobStore::FindRow(const std::string& id) {
  Statement row = db_->Prepare(absl::StrCat("SELECT ", kRowColumns, " FROM jobs WHERE id=?"));
  row.Bind(1, id);
  STITCHLAB_ASSIGN_OR_RETURN(bool found, row.Step());
  if (!found) return std::nullopt;
  v1::Job job;
  job.set_id(id);
  STITCHLAB_RETURN_IF_ERROR(ParseRow(row, 0, job));
  return job;
}

absl::StatusOr<std::vector<v1::Job>> JobStore::OfSweep(int64_t sweep_id) {
  std::vector<v1::Job> jobs;
  std::map<std::string, size_t> index;
  {
    Statement rows = db_->Prepare(absl::StrCat(
        "SELECT id, ", kRowColumns, " FROM jobs WHERE id IN (", kJobsOfSweep, ") ORDER BY id"));
    rows.Bind(1, sweep_id);
    for (;;) {
      STITCHLAB_ASSIGN_OR_RETURN(bool more, rows.Step());
      if (!more) break;
      v1::Job& job = jobs.emplace_back();
      job.set_id(rows.Text(0));
      STITCHLAB_RETURN_IF_ERROR(ParseRow(rows, 1, job));
      index.emplace(job.id(), jobs.size() - 1);
    }
  }
  // Each of the three side tables in one pass over the sweep's rows, ordered as Find() orders.
  const auto each = [&](const std::string& sql,
                        const std::function<void(Statement&, v1::Job&)>& add) -> absl::Status {
    Statement query = db_->Prepare(sql);
    query.Bind(1, sweep_id);
    for (;;) {
      STITCHLAB_ASSIGN_OR_RETURN(bool more, query.Step());
      if (!more) return absl::OkStatus();
      auto it = index.find(query.Text(0));
      if (it != index.end()) add(query, jobs[it->second]);
    }
  };
  STITCHLAB_RETURN_IF_ERROR(
      each(absl::StrCat("SELECT job_id, parent_id FROM job_deps WHERE job_id IN (", kJobsOfSweep,
                        ") ORDER BY job_id, parent_id"),
           [](Statement& q, v1::Job& job) { job.add_parent_ids(q.Text(1)); }));
  STITCHLAB_RETURN_IF_ERROR(
      each(absl::StrCat("SELECT job_id, name, digest FROM job_outputs WHERE job_id IN (",
                        kJobsOfSweep, ")"),
           [](Statement& q, v1::Job& job) { (*job.mutable_outputs())[q.Text(1)] = q.Text(2); }));
  // Ascending steps: the last one seen is the newest.
  STITCHLAB_RETURN_IF_ERROR(
      each(absl::StrCat("SELECT job_id, digest FROM job_checkpoints WHERE job_id IN (",
                        kJobsOfSweep, ") ORDER BY job_id, step"),
           [](Statement& q, v1::Job& job) { job.set_latest_checkpoint(q.Text(1)); }));
  return jobs;
}

absl::StatusOr<std::optional<v1::Job>> JobStore::Find(const std::string& id) {
  STITCHLAB_ASSIGN_OR_RETURN(std::optional<v1::Job> found, FindRow(id));
  if (!found) return std::nullopt;
  v1::Job& job = *found;
  {
    Statement parents = db_->Prepare("SELECT parent_id FROM job_deps WHERE job_id=? ORDER BY 1");
    parents.Bind(1, id);
    for (;;) {
      STITCHLAB_ASSIGN_OR_RETURN(bool more, parents.Step());
      if (!more) break;
      job.add_parent_ids(parents.Text(0));
    }
  }
  {
    Statement outputs = db_->Prepare("SELECT name, digest FROM job_outputs WHERE job_id=?");
    outputs.Bind(1, id);
    for (;;) {
      STITCHLAB_ASSIGN_OR_RETURN(bool more, outputs.Step());
      if (!more) break;
      (*job.mutable_outputs())[outputs.Text(0)] = outputs.Text(1);
    }
  }
  {
    Statement checkpoint = db_->Prepare(
        "SELECT digest FROM job_checkpoints WHERE job_id=? ORDER BY step DESC LIMIT 1");
    checkpoint.Bind(1, id);
    STITCHLAB_ASSIGN_OR_RETURN(bool found, checkpoint.Step());
    if (found) job.set_latest_checkpoint(checkpoint.Text(0));
  }
  return found;
}

absl::StatusOr<v1::Job> JobStore::Get(const std::string& id) {
  STITCHLAB_ASSIGN_OR_RETURN(std::optional<v1::Job> job, Find(id));
  if (!job) return absl::NotFoundError(absl::StrCat("job ", id, " not found"));
  return *std::move(job);
}

absl::StatusOr<std::string> JobStore::Resolve(const std::string& prefix) {
  if (prefix.empty()) return absl::InvalidArgumentError("job_id: required");
  Statement query = db_->Prepare("SELECT id FROM jobs WHERE id >= ? ORDER BY id LIMIT 2");
  query.Bind(1, prefix);
  std::vector<std::string> matches;
  for (;;) {
    STITCHLAB_ASSIGN_OR_RETURN(bool more, query.Step());
    if (!more) break;
    std::string id = query.Text(0);
    if (id.compare(0, prefix.size(), prefix) == 0) matches.push_back(std::move(id));
  }
  if (matches.empty()) return absl::NotFoundError(absl::StrCat("job ", prefix, " not found"));
  if (matches.size() > 1 && matches[0] != prefix) {
    return absl::InvalidArgumentError(absl::StrCat("job_id: '", prefix, "' is ambiguous"));
  }
  return matches[0];
}

absl::StatusOr<std::optional<std::string>> JobStore::NextReady(
    int64_t now_ms, const std::vector<v1::JobKind>& kinds) {
  int64_t mask = 0;
  for (v1::JobKind kind : kinds) mask |= int64_t{1} << kind;
  if (mask == 0) mask = ~int64_t{0};
  Statement query = db_->Prepare(
      "SELECT id FROM jobs WHERE state = 2 AND not_before_ms<=? AND ((1 << kind) & ?) != 0 "
      "ORDER BY priority DESC, created_ms, id LIMIT 1");
  static_assert(v1::JOB_STATE_READY == 2, "the partial index jobs_ready names state 2");
  query.Bind(1, now_ms).Bind(2, mask);
  STITCHLAB_ASSIGN_OR_RETURN(bool found, query.Step());
  if (!found) return std::nullopt;
  return query.Text(0);
}

absl::StatusOr<std::vector<std::string>> JobStore::ExpiredLeases(int64_t now_ms) {
  Statement query =
      db_->Prepare("SELECT id FROM jobs WHERE state = 3 AND lease_expires_ms<=? ORDER BY 1");
  static_assert(v1::JOB_STATE_LEASED == 3, "the partial index jobs_leased names state 3");
  query.Bind(1, now_ms);
  return query.TextColumn();
}

absl::StatusOr<std::optional<int64_t>> JobStore::NextBackoffEnd(int64_t now_ms) {
  Statement query =
      db_->Prepare("SELECT MIN(not_before_ms) FROM jobs WHERE state = 2 AND not_before_ms > ?");
  query.Bind(1, now_ms);
  STITCHLAB_RETURN_IF_ERROR(query.Step().status());
  if (query.IsNull(0)) return std::nullopt;
  return query.Int(0);
}

absl::StatusOr<std::vector<std::string>> JobStore::ChildIds(const std::string& id) {
  Statement query = db_->Prepare("SELECT job_id FROM job_deps WHERE parent_id=? ORDER BY 1");
  query.Bind(1, id);
  return query.TextColumn();
}

absl::StatusOr<std::vector<std::string>> JobStore::WithState(v1::JobState state, int limit) {
  Statement query = db_->Prepare("SELECT id FROM jobs WHERE state=? ORDER BY created_ms LIMIT ?");
  query.Bind(1, int64_t{state}).Bind(2, int64_t{limit});
  return query.TextColumn();
}

absl::Status JobStore::SetOutputs(const std::string& id,
                                  const std::map<std::string, std::string>& outputs) {
  for (const auto& [name, digest] : outputs) {
    STITCHLAB_RETURN_IF_ERROR(
        db_->Prepare("INSERT OR REPLACE INTO job_outputs (job_id, name, digest) VALUES (?,?,?)")
            .Bind(1, id)
            .Bind(2, name)
            .Bind(3, digest)
            .Run());
  }
  return absl::OkStatus();
}

absl::Status JobStore::AddCheckpoint(const std::string& id, int64_t step, const std::string& digest,
                                     int keep, int64_t snapshot_every) {
  STITCHLAB_RETURN_IF_ERROR(
      db_->Prepare("INSERT OR REPLACE INTO job_checkpoints (job_id, step, digest) VALUES (?,?,?)")
          .Bind(1, id)
          .Bind(2, step)
          .Bind(3, digest)
          .Run());
  return db_
      ->Prepare(
          "DELETE FROM job_checkpoints WHERE job_id=?1 AND NOT (?3 > 0 AND step % ?3 = 0) AND "
          "step NOT IN (SELECT step FROM job_checkpoints WHERE job_id=?1 ORDER BY step DESC "
          "LIMIT ?2)")
      .Bind(1, id)
      .Bind(2, int64_t{keep < 1 ? 1 : keep})
      .Bind(3, snapshot_every)
      .Run();
}

absl::StatusOr<std::vector<std::pair<int64_t, std::string>>> JobStore::Checkpoints(
    const std::string& id) {
  Statement query =
      db_->Prepare("SELECT step, digest FROM job_checkpoints WHERE job_id=? ORDER BY step");
  query.Bind(1, id);
  std::vector<std::pair<int64_t, std::string>> checkpoints;
  for (;;) {
    STITCHLAB_ASSIGN_OR_RETURN(bool more, query.Step());
    if (!more) break;
    checkpoints.emplace_back(query.Int(0), query.Text(1));
  }
  return checkpoints;
}

absl::StatusOr<uint64_t> JobStore::MaxLeaseToken() {
  Statement query = db_->Prepare("SELECT COALESCE(MAX(lease_token), 0) FROM jobs");
  STITCHLAB_RETURN_IF_ERROR(query.Step().status());
  return static_cast<uint64_t>(query.Int(0));
}

}  // namespace stitchlab::storage
