#include "client/cli_context.h"

#include <cstdio>

#include "absl/strings/str_cat.h"

namespace stitchlab::client {

absl::StatusOr<std::unique_ptr<v1::UserService::Stub>> CliContext::Stub() const {
  if (channel.token.empty()) {
    return absl::InvalidArgumentError("token: required (--token or STITCHLAB_TOKEN)");
  }
  absl::StatusOr<std::shared_ptr<grpc::Channel>> made = MakeChannel(channel);
  if (!made.ok()) return made.status();
  return v1::UserService::NewStub(*made);
}

int ReportError(const absl::Status& status) {
  std::fprintf(stderr, "stitchlab: %s\n", status.ToString().c_str());
  return 1;
}

}  // namespace stitchlab::client
