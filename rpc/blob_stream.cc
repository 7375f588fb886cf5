#include "rpc/blob_stream.h"

#include "absl/strings/str_cat.h"
#include "common/sha256.h"
#include "rpc/rpc_client.h"

namespace stitchlab {

absl::StatusOr<std::string> ReadBlobStream(grpc::ClientReaderInterface<v1::BlobChunk>* reader,
                                           const std::string& digest) {
  std::string data;
  v1::BlobChunk chunk;
  int64_t declared = -1;
  while (reader->Read(&chunk)) {
    if (declared < 0) {
      declared = chunk.total_size();
      data.reserve(static_cast<size_t>(declared));
    }
    data += chunk.data();
  }
  if (absl::Status finished = FromGrpc(reader->Finish()); !finished.ok()) return finished;
  if (declared >= 0 && static_cast<int64_t>(data.size()) != declared) {
    return absl::DataLossError(
        absl::StrCat("blob ", digest, ": received ", data.size(), " of ", declared, " bytes"));
  }
  const std::string actual = Sha256Hex(data);
  if (actual != digest) {
    return absl::DataLossError(absl::StrCat("blob ", digest, ": content hashes to ", actual));
  }
  return data;
}

std::string WriteBlobStream(grpc::ClientWriterInterface<v1::BlobChunk>* writer,
                            const std::string& data) {
  constexpr size_t kMessageBytes = 1 << 20;
  const std::string digest = Sha256Hex(data);
  v1::BlobChunk chunk;
  chunk.set_digest(digest);
  chunk.set_total_size(static_cast<int64_t>(data.size()));
  size_t offset = 0;
  do {
    chunk.set_data(data.substr(offset, kMessageBytes));
    offset += kMessageBytes;
    if (!writer->Write(chunk)) break;  // The server ended the call; Finish() tells why.
    chunk.clear_digest();
    chunk.clear_total_size();
  } while (offset < data.size());
  writer->WritesDone();
  return digest;
}

}  // namespace stitchlab
