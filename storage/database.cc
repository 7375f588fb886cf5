#include "storage/database.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "storage/schema.h"

namespace stitchlab::storage {
namespace {

// A URI that opens `path` immutable (no locks, no -wal or -shm files, nothing written). Sound
// only if no committed transaction waits in a write-ahead log, as a killed coordinator leaves.
absl::StatusOr<std::string> ImmutableUri(const std::string& path) {
  std::error_code error;
  const auto wal_size = std::filesystem::file_size(path + "-wal", error);
  if (!error && wal_size > 0) {
    return absl::FailedPreconditionError(absl::StrCat(
        path, ": its write-ahead log holds ", wal_size,
        " bytes not yet folded into the file; start it once without --read-only (or stop the "
        "coordinator that uses it cleanly) first"));
  }
  if (!std::filesystem::exists(path, error)) {
    return absl::NotFoundError(absl::StrCat(path, ": no such database"));
  }
  std::string uri = "file:";
  for (const char c : path) {
    if (c == '?' || c == '#' || c == '%') {
      absl::StrAppend(&uri, absl::StrFormat("%%%02X", static_cast<unsigned char>(c)));
    } else {
      uri += c;
    }
  }
  return uri + "?mode=ro&immutable=1";
}

}  // namespace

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
  std::string target = path;
  int mode = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  if (options.read_only) {
    absl::StatusOr<std::string> uri = ImmutableUri(path);
    if (!uri.ok()) return uri.status();
    target = *std::move(uri);
    mode = SQLITE_OPEN_READONLY | SQLITE_OPEN_URI;
  }
  const int rc = sqlite3_open_v2(target.c_str(), &raw, mode | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    absl::Status error = SqliteError(raw, rc, "open " + path);
    sqlite3_close(raw);
    return error;
  }
  std::unique_ptr<Database> db(new Database(raw, path));
  sqlite3_busy_timeout(raw, options.busy_timeout_ms);
  sqlite3_extended_result_codes(raw, 1);
  if (options.read_only) {
    db->read_only_ = true;
    if (absl::Status s = db->Exec("PRAGMA query_only=1; PRAGMA temp_store=MEMORY;"); !s.ok()) {
      return s;
    }
    Statement query = db->Prepare("PRAGMA user_version");
    absl::StatusOr<bool> row = query.Step();
    if (!row.ok()) return row.status();
    const int version = static_cast<int>(query.Int(0));
    const int newest = static_cast<int>(Migrations().size());
    if (version != newest) {
      return absl::FailedPreconditionError(
          absl::StrCat(path, ": schema version ", version, ", this build reads only version ",
                       newest, " read-only; open it once without --read-only to upgrade it"));
    }
    db->schema_version_ = version;
    return db;
  }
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
  if (options.max_bytes > 0) {
    int64_t page_size = 0;
    {
      Statement q = db->Prepare("PRAGMA page_size");
      absl::StatusOr<bool> row = q.Step();
      if (!row.ok()) return row.status();
      page_size = q.Int(0);
    }
    const int64_t pages = std::max<int64_t>(1, options.max_bytes / page_size);
    // SQLite keeps the limit at the current size if asked for less: full at once, not an error.
    if (absl::Status s = db->Exec(absl::StrCat("PRAGMA max_page_count = ", pages)); !s.ok()) {
      return s;
    }
  }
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

absl::Status Database::Begin(bool write) {
  if (write && read_only_) {
    return absl::FailedPreconditionError(
        absl::StrCat("database ", path_, " is open read-only: no changes are accepted"));
  }
  return Exec(write ? "BEGIN IMMEDIATE" : "BEGIN");
}

absl::Status Database::Commit() { return Exec("COMMIT"); }

absl::Status Database::Checkpoint(bool truncate) {
  std::lock_guard<std::recursive_mutex> lock(mu_);
  if (read_only_) return absl::OkStatus();
  return Exec(truncate ? "PRAGMA wal_checkpoint(TRUNCATE)" : "PRAGMA wal_checkpoint(PASSIVE)");
}

void Database::Rollback() {
  if (!sqlite3_get_autocommit(db_)) Exec("ROLLBACK").IgnoreError();
}

}  // namespace stitchlab::storage
