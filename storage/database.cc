#include "storage/database.h"

#include <cstdio>
#include <cstdlib>

#include "absl/strings/str_cat.h"
#include "storage/schema.h"

namespace stitchlab::storage {

absl::StatusOr<std::unique_ptr<Database>> Database::Open(const std::string& path,
                                                         const DatabaseOptions& options) {
  // Before SQLite initialises: no global memory statistics (a process-wide mutex taken on every
  // allocation); connections are serialised by Database itself.
  static const bool configured = [] {
    sqlite3_config(SQLITE_CONFIG_MEMSTATUS, 0);
    sqlite3_config(SQLITE_CONFIG_MULTITHREAD);
    return true;
  }();
  (void)configured;
  sqlite3* raw = nullptr;
  const int rc =
      sqlite3_open_v2(path.c_str(), &raw,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    absl::Status error = SqliteError(raw, rc, "open " + path);
    sqlite3_close(raw);
    return error;
  }
  std::unique_ptr<Database> db(new Database(raw, path));
  sqlite3_busy_timeout(raw, options.busy_timeout_ms);
  sqlite3_extended_result_codes(raw, 1);
  // WAL: readers never block the writer; synchronous=NORMAL is durable across process crashes,
  // which is the failure the coordinator must survive (SIGKILL); fsync happens at checkpoints.
  // The connection never checkpoints inside a request (wal_autocheckpoint=0): the coordinator's
  // housekeeping thread calls Checkpoint() every few seconds, so a large upload does not pay for
  // copying the log into the file.
  // The coordinator is the only process that opens the file, so it holds the lock for its whole
  // life (locking_mode=EXCLUSIVE): no lock syscalls per transaction, and a second coordinator on
  // the same file is refused instead of corrupting the queue's invariants.
  if (absl::Status s = db->Exec("PRAGMA locking_mode=EXCLUSIVE; PRAGMA journal_mode=WAL;"
                                "PRAGMA synchronous=NORMAL; PRAGMA foreign_keys=ON;"
                                "PRAGMA temp_store=MEMORY; PRAGMA wal_autocheckpoint=0;"
                                "PRAGMA journal_size_limit=67108864;");
      !s.ok()) {
    return s;
  }
  absl::StatusOr<int> version = Migrate(*db, options.target_version);
  if (!version.ok()) return version.status();
  db->schema_version_ = *version;
  return db;
}

Database::~Database() {
  for (auto& [sql, stmt] : statements_) sqlite3_finalize(stmt);
  sqlite3_close(db_);
}

Statement Database::Prepare(const std::string& sql) {
  auto it = statements_.find(sql);
  if (it == statements_.end()) {
    sqlite3_stmt* stmt = nullptr;
    const int rc = sqlite3_prepare_v3(db_, sql.c_str(), static_cast<int>(sql.size()),
                                      SQLITE_PREPARE_PERSISTENT, &stmt, nullptr);
    if (rc != SQLITE_OK) {
      std::fprintf(stderr, "stitchlab: bad SQL (%s): %s\n", sqlite3_errmsg(db_), sql.c_str());
      std::abort();
    }
    it = statements_.emplace(sql, stmt).first;
  }
  return Statement(it->second, db_);
}

absl::Status Database::Exec(const std::string& sql) {
  char* message = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message);
  if (rc != SQLITE_OK) {
    std::string text = message ? message : "";
    sqlite3_free(message);
    return SqliteError(db_, rc, absl::StrCat(sql.substr(0, 60), ": ", text));
  }
  return absl::OkStatus();
}

absl::Status Database::Begin(bool write) { return Exec(write ? "BEGIN IMMEDIATE" : "BEGIN"); }

absl::Status Database::Commit() { return Exec("COMMIT"); }

absl::Status Database::Checkpoint(bool truncate) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  return Exec(truncate ? "PRAGMA wal_checkpoint(TRUNCATE)" : "PRAGMA wal_checkpoint(PASSIVE)");
}

void Database::Rollback() {
  if (!sqlite3_get_autocommit(db_)) Exec("ROLLBACK").IgnoreError();
}

}  // namespace stitchlab::storage
