#include "storage/schema.h"

#include "absl/strings/str_cat.h"
#include "storage/database.h"

namespace stitchlab::storage {

const std::vector<std::string>& Migrations() {
  static const auto* migrations = new std::vector<std::string>{
      // 1: sweeps, the job graph, blobs, metric series, results, workers.
      R"sql(
      CREATE TABLE meta (key TEXT PRIMARY KEY, value INTEGER NOT NULL) WITHOUT ROWID;
      INSERT INTO meta VALUES ('next_worker', 1);
      CREATE TABLE sweeps (
        id INTEGER PRIMARY KEY, name TEXT NOT NULL, spec BLOB NOT NULL,
        created_ms INTEGER NOT NULL, cancelled INTEGER NOT NULL DEFAULT 0);
      CREATE INDEX sweeps_by_name ON sweeps(name, id);
      CREATE TABLE trials (
        id INTEGER PRIMARY KEY, sweep_id INTEGER NOT NULL REFERENCES sweeps(id),
        idx INTEGER NOT NULL, params BLOB NOT NULL, UNIQUE (sweep_id, idx));
      CREATE TABLE jobs (
        id TEXT PRIMARY KEY, kind INTEGER NOT NULL, spec BLOB NOT NULL, state INTEGER NOT NULL,
        priority INTEGER NOT NULL, attempt INTEGER NOT NULL, max_attempts INTEGER NOT NULL,
        not_before_ms INTEGER NOT NULL, worker_id TEXT NOT NULL DEFAULT '',
        lease_token INTEGER NOT NULL DEFAULT 0, lease_expires_ms INTEGER NOT NULL DEFAULT 0,
        error TEXT NOT NULL DEFAULT '', progress BLOB NOT NULL DEFAULT x'',
        created_ms INTEGER NOT NULL, updated_ms INTEGER NOT NULL,
        started_ms INTEGER NOT NULL DEFAULT 0) WITHOUT ROWID;
      CREATE TABLE trial_jobs (
        trial_id INTEGER NOT NULL REFERENCES trials(id), stage TEXT NOT NULL,
        job_id TEXT NOT NULL REFERENCES jobs(id), PRIMARY KEY (trial_id, stage));
      CREATE INDEX trial_jobs_by_job ON trial_jobs(job_id);
      CREATE TABLE job_deps (
        job_id TEXT NOT NULL REFERENCES jobs(id), parent_id TEXT NOT NULL REFERENCES jobs(id),
        PRIMARY KEY (job_id, parent_id)) WITHOUT ROWID;
      CREATE INDEX job_deps_by_parent ON job_deps(parent_id);
      CREATE TABLE job_outputs (
        job_id TEXT NOT NULL REFERENCES jobs(id), name TEXT NOT NULL, digest TEXT NOT NULL,
        PRIMARY KEY (job_id, name)) WITHOUT ROWID;
      CREATE TABLE blobs (
        digest TEXT PRIMARY KEY, size INTEGER NOT NULL, chunks INTEGER NOT NULL,
        created_ms INTEGER NOT NULL) WITHOUT ROWID;
      CREATE TABLE blob_chunks (
        digest TEXT NOT NULL REFERENCES blobs(digest) ON DELETE CASCADE, idx INTEGER NOT NULL,
        chunk_digest TEXT NOT NULL, data BLOB NOT NULL, PRIMARY KEY (digest, idx));
      CREATE TABLE metrics (
        job_id TEXT NOT NULL, key TEXT NOT NULL, step INTEGER NOT NULL, value REAL NOT NULL,
        PRIMARY KEY (job_id, key, step)) WITHOUT ROWID;
      CREATE TABLE results (
        job_id TEXT PRIMARY KEY REFERENCES jobs(id), result BLOB NOT NULL,
        created_ms INTEGER NOT NULL) WITHOUT ROWID;
      CREATE TABLE workers (
        id TEXT PRIMARY KEY, name TEXT NOT NULL, host TEXT NOT NULL, threads INTEGER NOT NULL,
        registered_ms INTEGER NOT NULL, last_seen_ms INTEGER NOT NULL,
        current_job TEXT NOT NULL DEFAULT '', jobs_done INTEGER NOT NULL DEFAULT 0) WITHOUT ROWID;
      )sql",
      // 2: the event log, periodic checkpoints, and the queue indexes. Events are clustered by
      // job (one B-tree, no separate index), and the queue indexes are partial: they hold only
      // the ready jobs (lease order) and the leased ones (expiry), so finished jobs cost nothing.
      R"sql(
      CREATE TABLE events (
        job_id TEXT NOT NULL, seq INTEGER NOT NULL, ts_ms INTEGER NOT NULL,
        from_state INTEGER NOT NULL, to_state INTEGER NOT NULL, attempt INTEGER NOT NULL,
        detail TEXT NOT NULL, PRIMARY KEY (job_id, seq)) WITHOUT ROWID;
      CREATE TABLE job_checkpoints (
        job_id TEXT NOT NULL REFERENCES jobs(id), step INTEGER NOT NULL, digest TEXT NOT NULL,
        PRIMARY KEY (job_id, step)) WITHOUT ROWID;
      CREATE INDEX jobs_ready ON jobs(priority DESC, created_ms, id) WHERE state = 2;
      CREATE INDEX jobs_leased ON jobs(lease_expires_ms) WHERE state = 3;
      )sql",
  };
  return *migrations;
}

absl::StatusOr<int> Migrate(Database& db, int target_version) {
  const int newest = static_cast<int>(Migrations().size());
  const int target = target_version < 0 ? newest : target_version;
  int version = 0;
  for (;;) {
    absl::StatusOr<int> step = db.Transaction([&]() -> absl::StatusOr<int> {
      int current = 0;
      {
        Statement query = db.Prepare("PRAGMA user_version");
        absl::StatusOr<bool> row = query.Step();
        if (!row.ok()) return row.status();
        current = static_cast<int>(query.Int(0));
      }
      if (current > newest) {
        return absl::FailedPreconditionError(absl::StrCat(
            db.path(), ": schema version ", current, " is newer than this build (", newest, ")"));
      }
      if (current >= target) return current;
      if (absl::Status s = db.Exec(Migrations()[current]); !s.ok()) return s;
      if (absl::Status s = db.Exec(absl::StrCat("PRAGMA user_version = ", current + 1)); !s.ok()) {
        return s;
      }
      return -1;  // Migrated one step; loop to read the new version.
    });
    if (!step.ok()) return step.status();
    if (*step >= 0) {
      version = *step;
      break;
    }
  }
  return version;
}

}  // namespace stitchlab::storage
