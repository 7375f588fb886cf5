#include "storage/database.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "storage/schema.h"
#include "testing/temp_dir.h"

namespace stitchlab::storage {
namespace {

using ::testing::HasSubstr;

TEST(DatabaseTest, OpensInWalModeAtNewestSchema) {
  testing::TempDir dir;
  auto db = Database::Open(dir.File("a.db"));
  ASSERT_TRUE(db.ok()) << db.status();
  EXPECT_EQ((*db)->SchemaVersion(), static_cast<int>(Migrations().size()));
  auto mode = (*db)->Read([&]() -> absl::StatusOr<std::string> {
    Statement q = (*db)->Prepare("PRAGMA journal_mode");
    auto row = q.Step();
    if (!row.ok()) return row.status();
    return q.Text(0);
  });
  ASSERT_TRUE(mode.ok());
  EXPECT_EQ(*mode, "wal");
}

TEST(DatabaseTest, UpgradeFromVersionOneKeepsDataAndAddsTables) {
  testing::TempDir dir;
  const std::string path = dir.File("old.db");
  {
    DatabaseOptions v1;
    v1.target_version = 1;
    auto db = Database::Open(path, v1);
    ASSERT_TRUE(db.ok()) << db.status();
    ASSERT_EQ((*db)->SchemaVersion(), 1);
    ASSERT_TRUE((*db)
                    ->Transaction([&] {
                      return (*db)->Exec(
                          "INSERT INTO sweeps (name, spec, created_ms) VALUES ('kept', x'', 7)");
                    })
                    .ok());
    // Version 1 has no event log yet.
    EXPECT_FALSE((*db)->Read([&] { return (*db)->Exec("SELECT * FROM events"); }).ok());
  }
  auto db = Database::Open(path);
  ASSERT_TRUE(db.ok()) << db.status();
  EXPECT_EQ((*db)->SchemaVersion(), 2);
  auto name = (*db)->Read([&]() -> absl::StatusOr<std::string> {
    Statement q = (*db)->Prepare("SELECT name FROM sweeps");
    auto row = q.Step();
    if (!row.ok()) return row.status();
    return q.Text(0);
  });
  ASSERT_TRUE(name.ok());
  EXPECT_EQ(*name, "kept");
  EXPECT_TRUE((*db)->Read([&] { return (*db)->Exec("SELECT * FROM events"); }).ok());
}

TEST(DatabaseTest, RefusesSchemaNewerThanBuild) {
  testing::TempDir dir;
  const std::string path = dir.File("future.db");
  {
    auto db = Database::Open(path);
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE((*db)->Exec("PRAGMA user_version = 99").ok());
  }
  auto db = Database::Open(path);
  ASSERT_FALSE(db.ok());
  EXPECT_THAT(std::string(db.status().message()), HasSubstr("schema version 99 is newer"));
}

TEST(DatabaseTest, FailedTransactionRollsBack) {
  testing::TempDir dir;
  auto db = Database::Open(dir.File("r.db"));
  ASSERT_TRUE(db.ok());
  absl::Status s = (*db)->Transaction([&]() -> absl::Status {
    absl::Status inserted =
        (*db)->Exec("INSERT INTO sweeps (name, spec, created_ms) VALUES ('gone', x'', 1)");
    if (!inserted.ok()) return inserted;
    return absl::InternalError("abort");
  });
  EXPECT_FALSE(s.ok());
  auto count = (*db)->Read([&]() -> absl::StatusOr<int64_t> {
    Statement q = (*db)->Prepare("SELECT COUNT(*) FROM sweeps");
    auto row = q.Step();
    if (!row.ok()) return row.status();
    return q.Int(0);
  });
  ASSERT_TRUE(count.ok());
  EXPECT_EQ(*count, 0);
}

TEST(DatabaseTest, ReadOnlyFileRefusesWritesWithClearError) {
  testing::TempDir dir;
  const std::string path = dir.File("ro.db");
  { ASSERT_TRUE(Database::Open(path).ok()); }
  // A read-only connection stands in for a file the process may not write.
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  const int rc =
      sqlite3_exec(raw, "INSERT INTO sweeps (name, spec, created_ms) VALUES ('x', x'', 1)", nullptr,
                   nullptr, nullptr);
  absl::Status s = SqliteError(raw, rc, "insert");
  sqlite3_close(raw);
  EXPECT_TRUE(absl::IsFailedPrecondition(s)) << s;
  EXPECT_THAT(std::string(s.message()), HasSubstr("not writable"));
}

}  // namespace
}  // namespace stitchlab::storage
