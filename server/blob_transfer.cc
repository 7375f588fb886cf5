#include "server/blob_transfer.h"

#include "absl/strings/str_cat.h"
#include "common/sha256.h"
#include "common/status_macros.h"
#include "rpc/grpc_status.h"
#include "server/auth.h"
#include "storage/blob_store.h"

namespace stitchlab::server {

grpc::Status CheckBlobRead(Role role, const v1::GetBlobRequest& request, Scheduler* scheduler,
                           storage::Database* db) {
  if (role == Role::kAdmin) return grpc::Status::OK;
  const std::string& digest = request.digest();
  if (!IsSha256Hex(digest)) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        "digest: must be 64 lowercase hex characters (SHA-256)");
  }
  storage::BlobStore blobs(db);
  absl::StatusOr<bool> allowed = db->Read([&]() -> absl::StatusOr<bool> {
    STITCHLAB_ASSIGN_OR_RETURN(const std::optional<storage::BlobInfo> info, blobs.Info(digest));
    if (!info) return absl::NotFoundError("blob " + digest + " not found");
    if (role == Role::kUser) return blobs.IsReferenced(digest);
    if (request.job_id().empty()) {
      return absl::InvalidArgumentError(
          "job_id: the worker role reads blobs only for a job it holds; name the job and its "
          "lease token");
    }
    STITCHLAB_RETURN_IF_ERROR(scheduler->HeldJob(request.job_id(), request.token()).status());
    return blobs.IsInputOrCheckpointOf(request.job_id(), digest);
  });
  if (!allowed.ok()) return ToGrpc(allowed.status());
  if (*allowed) return grpc::Status::OK;
  return grpc::Status(
      grpc::StatusCode::PERMISSION_DENIED,
      role == Role::kUser
          ? absl::StrCat("blob ", digest,
                         " is not a job output or checkpoint; the user role reads only those")
          : absl::StrCat("blob ", digest, " is not an input or checkpoint of job ",
                         request.job_id()));
}

grpc::Status SendBlob(storage::Database* db, const std::string& digest,
                      grpc::ServerWriter<v1::BlobChunk>* writer) {
  if (!IsSha256Hex(digest)) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        "digest: must be 64 lowercase hex characters (SHA-256)");
  }
  storage::BlobStore blobs(db);
  auto info = db->Read([&] { return blobs.Info(digest); });
  if (!info.ok()) return ToGrpc(info.status());
  if (!*info) return grpc::Status(grpc::StatusCode::NOT_FOUND, "blob " + digest + " not found");
  v1::BlobChunk message;
  message.set_digest(digest);
  message.set_total_size((*info)->size);
  if ((*info)->chunks == 0) {
    writer->Write(message);
    return grpc::Status::OK;
  }
  for (int64_t i = 0; i < (*info)->chunks; ++i) {
    // Chunks are immutable once their blob row exists, so reading them in separate snapshots
    // is safe and keeps the database free for writers between chunks.
    absl::StatusOr<std::string> chunk = db->Read([&] { return blobs.ReadChunk(digest, i); });
    if (!chunk.ok()) return ToGrpc(chunk.status());
    *message.mutable_data() = std::move(*chunk);
    if (!writer->Write(message)) return grpc::Status(grpc::StatusCode::CANCELLED, "client left");
    message.clear_digest();
    message.clear_total_size();
  }
  return grpc::Status::OK;
}

grpc::Status ReceiveBlob(storage::Database* db, const Clock* clock, int64_t max_bytes,
                         grpc::ServerReader<v1::BlobChunk>* reader, v1::PutBlobResponse* response) {
  v1::BlobChunk message;
  if (!reader->Read(&message)) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "empty upload: no first message");
  }
  const std::string digest = message.digest();
  const int64_t declared = message.total_size();
  if (!IsSha256Hex(digest)) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        "digest: the first message must name a SHA-256 (64 lowercase hex)");
  }
  if (declared < 0 || declared > max_bytes) {
    return grpc::Status(
        grpc::StatusCode::INVALID_ARGUMENT,
        absl::StrCat("total_size: must be in [0, ", max_bytes, "], got ", declared));
  }
  // Keep the received messages' buffers as they are (swapped out, not copied): the store
  // borrows pieces that are exactly one chunk long.
  std::vector<std::string> pieces;
  int64_t received = 0;
  do {
    received += static_cast<int64_t>(message.data().size());
    if (received > declared) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                          absl::StrCat("data: more bytes than the declared total_size ", declared));
    }
    if (!message.data().empty()) message.mutable_data()->swap(pieces.emplace_back());
  } while (reader->Read(&message));
  if (received != declared) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        absl::StrCat("data: received ", received, " bytes of the declared ",
                                     declared, " (upload cut short)"));
  }
  storage::BlobStore blobs(db);
  auto put = db->Transaction([&] { return blobs.Put(pieces, digest, clock->NowMs()); });
  if (!put.ok()) return ToGrpc(put.status());
  response->set_digest(put->digest);
  response->set_size(declared);
  response->set_already_stored(put->existed);
  return grpc::Status::OK;
}

grpc::Status ServeGetBlob(const grpc::ServerContext& context, const TokenTable& tokens,
                          const v1::GetBlobRequest& request, Scheduler* scheduler,
                          storage::Database* db, grpc::ServerWriter<v1::BlobChunk>* writer) {
  absl::StatusOr<Role> role = CallerRole(context, tokens);
  if (!role.ok()) return ToGrpc(role.status());
  if (grpc::Status denied = CheckBlobRead(*role, request, scheduler, db); !denied.ok()) {
    return denied;
  }
  return SendBlob(db, request.digest(), writer);
}

}  // namespace stitchlab::server
