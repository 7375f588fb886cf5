#pragma once

#include <map>
#include <string>

#include "storage/database.h"

namespace stitchlab::testing {

// Row counts of every table: equal snapshots before and after a refused request show that the
// request changed nothing.
inline std::map<std::string, int64_t> RowCounts(storage::Database& db) {
  std::map<std::string, int64_t> counts;
  auto read = db.Read([&]() -> absl::Status {
    std::vector<std::string> tables;
    {
      storage::Statement q = db.Prepare("SELECT name FROM sqlite_master WHERE type='table'");
      for (;;) {
        auto more = q.Step();
        if (!more.ok()) return more.status();
        if (!*more) break;
        tables.push_back(q.Text(0));
      }
    }
    for (const std::string& table : tables) {
      storage::Statement q = db.Prepare("SELECT COUNT(*) FROM \"" + table + "\"");
      auto row = q.Step();
      if (!row.ok()) return row.status();
      counts[table] = q.Int(0);
    }
    return absl::OkStatus();
  });
  if (!read.ok()) counts["<error>"] = -1;
  return counts;
}

}  // namespace stitchlab::testing
