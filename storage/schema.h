#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace stitchlab::storage {

class Database;

// Migration i (0-based) takes the schema from version i to i + 1. Append only: a released
// migration never changes, since databases in the field have already run it.
const std::vector<std::string>& Migrations();

// Brings the schema to `target_version` (-1: the newest) inside one transaction per step and
// returns the version reached. A database newer than this build is refused.
absl::StatusOr<int> Migrate(Database& db, int target_version);

}  // namespace stitchlab::storage
