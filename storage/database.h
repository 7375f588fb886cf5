#pragma once

#include <sqlite3.h>

#include <memory>
#include <mutex>
#include <string>
#include <type_traits>
#include <unordered_map>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "storage/statement.h"

namespace stitchlab::storage {

struct DatabaseOptions {
  int busy_timeout_ms = 5000;
  // Schema version to migrate to; -1 = the newest. Lower values exist for upgrade tests.
  int target_version = -1;
  // Serve an existing file without changing it: opened read-only, every Transaction() refused
  // with FAILED_PRECONDITION. The schema must already be the newest.
  bool read_only = false;
  // Upper bound on the database file (SQLite's max_page_count); 0: none. Past it every write
  // fails with RESOURCE_EXHAUSTED, exactly as on a full disk, and nothing committed is touched.
  int64_t max_bytes = 0;
};

// The one SQLite connection of a process, in WAL mode. All access goes through Read() or
// Transaction(), which serialise callers on an internal (recursive) lock, so a Database is safe
// to share between threads; a Transaction() nested in another joins the outer one.
// Invariants: the schema is at `SchemaVersion()` for the connection's whole life; every write
// happens inside BEGIN IMMEDIATE ... COMMIT, so a crash leaves either all of a change or none.
class Database {
 public:
  static absl::StatusOr<std::unique_ptr<Database>> Open(const std::string& path,
                                                        const DatabaseOptions& options = {});
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  // Runs `fn` (returning absl::Status or absl::StatusOr<T>) in a write transaction, committed
  // iff `fn` succeeded.
  template <typename F>
  auto Transaction(F&& fn) -> decltype(fn()) {
    return Run(/*write=*/true, std::forward<F>(fn));
  }
  // Runs `fn` on a consistent read snapshot.
  template <typename F>
  auto Read(F&& fn) -> decltype(fn()) {
    return Run(/*write=*/false, std::forward<F>(fn));
  }

  // A cached prepared statement for constant SQL text. Call only inside Read() or Transaction().
  // SQL that does not compile is a programming error and aborts.
  Statement Prepare(const std::string& sql);
  // Runs SQL text that may hold several statements (schema, pragmas).
  absl::Status Exec(const std::string& sql);

  // Copies the write-ahead log into the database file; `truncate` also empties the log file
  // (on clean shutdown). The connection never checkpoints by itself: call this periodically.
  absl::Status Checkpoint(bool truncate = false);

  int SchemaVersion() const { return schema_version_; }
  bool read_only() const { return read_only_; }
  const std::string& path() const { return path_; }
  sqlite3* handle() { return db_; }

 private:
  Database(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  absl::Status Begin(bool write);
  absl::Status Commit();
  void Rollback();

  template <typename F>
  auto Run(bool write, F&& fn) -> decltype(fn()) {
    std::lock_guard<std::recursive_mutex> lock(mu_);
    if (depth_ > 0) return fn();
    if (absl::Status begun = Begin(write); !begun.ok()) return begun;
    ++depth_;
    auto result = fn();
    --depth_;
    if (!StatusOf(result).ok()) {
      Rollback();
      return result;
    }
    if (absl::Status committed = Commit(); !committed.ok()) {
      Rollback();
      return committed;
    }
    return result;
  }
  static const absl::Status& StatusOf(const absl::Status& s) { return s; }
  template <typename T>
  static absl::Status StatusOf(const absl::StatusOr<T>& s) {
    return s.status();
  }

  std::recursive_mutex mu_;
  sqlite3* db_;
  std::string path_;
  int depth_ = 0;
  int schema_version_ = 0;
  bool read_only_ = false;
  std::unordered_map<std::string, sqlite3_stmt*> statements_;
};

}  // namespace stitchlab::storage
