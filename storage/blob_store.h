#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "storage/database.h"

namespace stitchlab::storage {

inline constexpr int64_t kBlobChunkBytes = 1 << 20;

struct BlobInfo {
  int64_t size = 0;
  int64_t chunks = 0;
};

// Content-addressed, write-once blobs (datasets, checkpoints, sample sets, figures) kept as
// ~1 MiB chunk rows, each with its own SHA-256 so a read detects corruption chunk by chunk.
// Invariant: a `blobs` row exists only together with all of its chunks (one transaction).
// Call inside Database::Read() or Transaction().
class BlobStore {
 public:
  explicit BlobStore(Database* db) : db_(db) {}

  // Stores `data` under its SHA-256. If `declared_digest` is non-empty it must match the
  // content. Storing a blob that exists already is a no-op that reports `existed`.
  struct PutResult {
    std::string digest;
    bool existed = false;
  };
  absl::StatusOr<PutResult> Put(std::string_view data, std::string_view declared_digest,
                                int64_t now_ms);
  // The same for a blob that arrived in pieces (an upload stream): pieces of exactly
  // kBlobChunkBytes are stored as they are, without copying.
  absl::StatusOr<PutResult> Put(const std::vector<std::string>& pieces,
                                std::string_view declared_digest, int64_t now_ms);
  absl::StatusOr<std::optional<BlobInfo>> Info(const std::string& digest);
  // Chunk `index` of the blob, verified against its stored hash (DATA_LOSS if it differs).
  absl::StatusOr<std::string> ReadChunk(const std::string& digest, int64_t index);
  // The whole blob, verified against its digest.
  absl::StatusOr<std::string> ReadAll(const std::string& digest);
  // Whether a job output or a checkpoint names the blob (what the user role may read).
  absl::StatusOr<bool> IsReferenced(const std::string& digest);
  // Whether the blob is an output of one of the job's parents or one of its checkpoints (what
  // the worker holding the job may read).
  absl::StatusOr<bool> IsInputOrCheckpointOf(const std::string& job_id, const std::string& digest);
  // Deletes blobs older than `now_ms - grace_ms` that no job output or checkpoint references.
  absl::StatusOr<int> CollectGarbage(int64_t now_ms, int64_t grace_ms);

 private:
  Database* db_;
};

}  // namespace stitchlab::storage
