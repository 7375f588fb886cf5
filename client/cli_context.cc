#include "client/cli_context.h"

#include <cstdio>

#include "absl/strings/str_cat.h"
#include "rpc/blob_stream.h"

namespace stitchlab::client {

absl::StatusOr<std::unique_ptr<UserStub>> CliContext::Stub() const {
  if (channel.token.empty()) {
    return absl::InvalidArgumentError("token: required (--token or STITCHLAB_TOKEN)");
  }
  absl::StatusOr<std::shared_ptr<grpc::Channel>> made = MakeChannel(channel);
  if (!made.ok()) return made.status();
  return v1::UserService::NewStub(*made);
}

absl::StatusOr<std::string> CliContext::FetchBlob(const std::string& digest) const {
  auto stub = Stub();
  if (!stub.ok()) return stub.status();
  grpc::ClientContext context;
  Prepare(&context, 0);
  v1::GetBlobRequest request;
  request.set_digest(digest);
  auto reader = (*stub)->GetBlob(&context, request);
  return ReadBlobStream(reader.get(), digest);
}

int ReportError(const absl::Status& status) {
  std::fprintf(stderr, "stitchlab: %s\n", status.ToString().c_str());
  return 1;
}

}  // namespace stitchlab::client
