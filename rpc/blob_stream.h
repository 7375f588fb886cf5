#pragma once

#include <string>

#include "absl/status/statusor.h"
#include "grpcpp/support/sync_stream.h"
#include "stitchlab/v1/service.grpc.pb.h"

namespace stitchlab {

// Reads a whole blob stream and verifies size and SHA-256 against `digest`. Finishes the call.
absl::StatusOr<std::string> ReadBlobStream(grpc::ClientReaderInterface<v1::BlobChunk>* reader,
                                           const std::string& digest);

// Writes `data` as an upload stream in 1 MiB messages, the first naming its digest and size.
// Returns the digest; the caller finishes the call and reads the response.
std::string WriteBlobStream(grpc::ClientWriterInterface<v1::BlobChunk>* writer,
                            const std::string& data);

}  // namespace stitchlab
