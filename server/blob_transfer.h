#pragma once

#include <cstdint>
#include <string>

#include "common/clock.h"
#include "server/auth.h"
#include "server/scheduler.h"
#include "stitchlab/v1/service.grpc.pb.h"
#include "stitchlab/v1/service.pb.h"
#include "storage/database.h"

namespace stitchlab::server {

inline constexpr int64_t kDefaultMaxBlobBytes = int64_t{4} << 30;

// Whether the caller may read the blob `request` names: an admin any blob; a user the outputs and
// checkpoints of jobs (not uploads that no job has claimed); a worker only the inputs (its job's
// parents' outputs) and checkpoints of a job it holds, named by job_id and its live lease token.
// NOT_FOUND for a blob that is not stored, PERMISSION_DENIED naming the rule otherwise.
grpc::Status CheckBlobRead(Role role, const v1::GetBlobRequest& request, Scheduler* scheduler,
                           storage::Database* db);

// GetBlob of both services: CheckBlobRead for the caller's role, then SendBlob.
grpc::Status ServeGetBlob(const grpc::ServerContext& context, const TokenTable& tokens,
                          const v1::GetBlobRequest& request, Scheduler* scheduler,
                          storage::Database* db, grpc::ServerWriter<v1::BlobChunk>* writer);

// Streams a stored blob: the first message names the digest and size; chunks are verified as
// they are read, so corruption ends the stream with DATA_LOSS before bad bytes are sent.
grpc::Status SendBlob(storage::Database* db, const std::string& digest,
                      grpc::ServerWriter<v1::BlobChunk>* writer);

// Receives an upload: the first message must declare the digest and total size; the content
// must match both. Nothing is stored unless the whole blob arrived and verified.
grpc::Status ReceiveBlob(storage::Database* db, const Clock* clock, int64_t max_bytes,
                         grpc::ServerReader<v1::BlobChunk>* reader, v1::PutBlobResponse* response);

}  // namespace stitchlab::server
