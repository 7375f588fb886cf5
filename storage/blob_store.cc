#include "storage/blob_store.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "common/sha256.h"
#include "common/status_macros.h"

namespace stitchlab::storage {

absl::StatusOr<BlobStore::PutResult> BlobStore::Put(std::string_view data,
                                                    std::string_view declared_digest,
                                                    int64_t now_ms) {
  std::vector<std::string> pieces;
  for (size_t offset = 0; offset < data.size(); offset += kBlobChunkBytes) {
    pieces.emplace_back(data.substr(offset, kBlobChunkBytes));
  }
  return Put(pieces, declared_digest, now_ms);
}

absl::StatusOr<BlobStore::PutResult> BlobStore::Put(const std::vector<std::string>& pieces,
                                                    std::string_view declared_digest,
                                                    int64_t now_ms) {
  // Cut the pieces into chunks, borrowing every piece that is already exactly one chunk.
  std::vector<std::string_view> chunks;
  std::vector<std::string> joined;  // owns chunks assembled from unaligned pieces.
  joined.reserve(pieces.size() + 1);
  std::string pending;
  for (const std::string& piece : pieces) {
    std::string_view rest = piece;
    if (pending.empty() && rest.size() == static_cast<size_t>(kBlobChunkBytes)) {
      chunks.push_back(rest);
      continue;
    }
    while (!rest.empty()) {
      const size_t take = std::min(rest.size(), kBlobChunkBytes - pending.size());
      pending.append(rest.substr(0, take));
      rest.remove_prefix(take);
      if (pending.size() == static_cast<size_t>(kBlobChunkBytes)) {
        chunks.push_back(joined.emplace_back(std::move(pending)));
        pending.clear();
      }
    }
  }
  if (!pending.empty()) chunks.push_back(joined.emplace_back(std::move(pending)));

  Sha256 whole;
  std::vector<std::string> chunk_digests;
  int64_t size = 0;
  for (std::string_view chunk : chunks) {
    whole.Update(chunk);
    chunk_digests.push_back(Sha256Hex(chunk));
    size += static_cast<int64_t>(chunk.size());
  }
  PutResult result{whole.FinishHex(), false};
  if (!declared_digest.empty() && declared_digest != result.digest) {
    return absl::InvalidArgumentError(absl::StrCat("digest: declared ",
                                                   std::string(declared_digest),
                                                   " but the content hashes to ", result.digest));
  }
  STITCHLAB_ASSIGN_OR_RETURN(std::optional<BlobInfo> existing, Info(result.digest));
  if (existing) {
    result.existed = true;
    return result;
  }
  STITCHLAB_RETURN_IF_ERROR(
      db_->Prepare("INSERT INTO blobs (digest, size, chunks, created_ms) VALUES (?,?,?,?)")
          .Bind(1, result.digest)
          .Bind(2, size)
          .Bind(3, static_cast<int64_t>(chunks.size()))
          .Bind(4, now_ms)
          .Run());
  for (size_t i = 0; i < chunks.size(); ++i) {
    STITCHLAB_RETURN_IF_ERROR(
        db_->Prepare("INSERT INTO blob_chunks (digest, idx, chunk_digest, data) VALUES (?,?,?,?)")
            .Bind(1, result.digest)
            .Bind(2, static_cast<int64_t>(i))
            .Bind(3, chunk_digests[i])
            .BindBlobNoCopy(4, chunks[i])
            .Run());
  }
  return result;
}

absl::StatusOr<std::optional<BlobInfo>> BlobStore::Info(const std::string& digest) {
  Statement query = db_->Prepare("SELECT size, chunks FROM blobs WHERE digest=?");
  query.Bind(1, digest);
  STITCHLAB_ASSIGN_OR_RETURN(bool found, query.Step());
  if (!found) return std::nullopt;
  return BlobInfo{query.Int(0), query.Int(1)};
}

absl::StatusOr<std::string> BlobStore::ReadChunk(const std::string& digest, int64_t index) {
  Statement query =
      db_->Prepare("SELECT chunk_digest, data FROM blob_chunks WHERE digest=? AND idx=?");
  query.Bind(1, digest).Bind(2, index);
  STITCHLAB_ASSIGN_OR_RETURN(bool found, query.Step());
  if (!found) {
    return absl::DataLossError(absl::StrCat("blob ", digest, ": chunk ", index, " is missing"));
  }
  std::string data = query.Blob(1);
  if (Sha256Hex(data) != query.Text(0)) {
    return absl::DataLossError(absl::StrCat("blob ", digest, ": chunk ", index, " is corrupt"));
  }
  return data;
}

absl::StatusOr<std::string> BlobStore::ReadAll(const std::string& digest) {
  STITCHLAB_ASSIGN_OR_RETURN(std::optional<BlobInfo> info, Info(digest));
  if (!info) return absl::NotFoundError(absl::StrCat("blob ", digest, " not found"));
  std::string data;
  data.reserve(info->size);
  for (int64_t i = 0; i < info->chunks; ++i) {
    STITCHLAB_ASSIGN_OR_RETURN(std::string chunk, ReadChunk(digest, i));
    data += chunk;
  }
  if (Sha256Hex(data) != digest) {
    return absl::DataLossError(absl::StrCat("blob ", digest, ": content does not match digest"));
  }
  return data;
}

absl::StatusOr<bool> BlobStore::IsReferenced(const std::string& digest) {
  Statement query = db_->Prepare(
      "SELECT EXISTS (SELECT 1 FROM job_outputs WHERE digest = ?1) OR "
      "EXISTS (SELECT 1 FROM job_checkpoints WHERE digest = ?1)");
  query.Bind(1, digest);
  STITCHLAB_ASSIGN_OR_RETURN(const bool row, query.Step());
  return row && query.Int(0) != 0;
}

absl::StatusOr<bool> BlobStore::IsInputOrCheckpointOf(const std::string& job_id,
                                                      const std::string& digest) {
  Statement query = db_->Prepare(
      "SELECT EXISTS (SELECT 1 FROM job_deps d JOIN job_outputs o ON o.job_id = d.parent_id "
      "WHERE d.job_id = ?1 AND o.digest = ?2) OR "
      "EXISTS (SELECT 1 FROM job_checkpoints WHERE job_id = ?1 AND digest = ?2)");
  query.Bind(1, job_id).Bind(2, digest);
  STITCHLAB_ASSIGN_OR_RETURN(const bool row, query.Step());
  return row && query.Int(0) != 0;
}

absl::StatusOr<int> BlobStore::CollectGarbage(int64_t now_ms, int64_t grace_ms) {
  Statement query = db_->Prepare(
      "DELETE FROM blobs WHERE created_ms < ? AND digest NOT IN (SELECT digest FROM job_outputs) "
      "AND digest NOT IN (SELECT digest FROM job_checkpoints)");
  query.Bind(1, now_ms - grace_ms);
  STITCHLAB_RETURN_IF_ERROR(query.Run());
  return sqlite3_changes(db_->handle());
}

}  // namespace stitchlab::storage
