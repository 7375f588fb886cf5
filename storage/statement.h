#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace stitchlab::storage {

// A borrowed, cached prepared statement. Bind parameters are 1-based as in SQLite. On destruction
// the statement is reset and its bindings cleared, ready for the next user of the cache. Must not
// outlive the Database that prepared it; used by one thread at a time (the Database's lock holder).
class Statement {
 public:
  Statement(sqlite3_stmt* stmt, sqlite3* db) : stmt_(stmt), db_(db) {}
  ~Statement();
  Statement(Statement&& other) noexcept : stmt_(other.stmt_), db_(other.db_) {
    other.stmt_ = nullptr;
  }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& Bind(int index, int64_t value);
  Statement& Bind(int index, double value);
  Statement& Bind(int index, std::string_view text);
  Statement& Bind(int index, const char* text) { return Bind(index, std::string_view(text)); }
  Statement& BindBlob(int index, std::string_view bytes);
  // Binds without copying: `bytes` must stay valid until the statement has run.
  Statement& BindBlobNoCopy(int index, std::string_view bytes);
  Statement& BindNull(int index);

  // Advances to the next row: true if a row is available, false when done.
  absl::StatusOr<bool> Step();
  // Runs a statement that returns no rows.
  absl::Status Run();
  // Steps through every remaining row and returns its first column as text.
  absl::StatusOr<std::vector<std::string>> TextColumn();

  int64_t Int(int column) const { return sqlite3_column_int64(stmt_, column); }
  double Real(int column) const { return sqlite3_column_double(stmt_, column); }
  std::string Text(int column) const;
  std::string Blob(int column) const;
  bool IsNull(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_NULL; }

 private:
  sqlite3_stmt* stmt_;
  sqlite3* db_;
};

// Maps an SQLite result code to a Status whose message says what the database could not do.
absl::Status SqliteError(sqlite3* db, int code, std::string_view context);

}  // namespace stitchlab::storage
