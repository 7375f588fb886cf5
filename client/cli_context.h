#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "proto/rpc_client.h"
#include "stitchlab/v1/service.grpc.pb.h"

namespace stitchlab::client {

// What every verb shares: where the coordinator is, the token, the output format.
struct CliContext {
  ChannelOptions channel;
  std::string format = "table";  // table | csv | json

  absl::StatusOr<std::unique_ptr<v1::UserService::Stub>> Stub() const;
  // Downloads a blob from the coordinator and verifies its digest.
  absl::StatusOr<std::string> FetchBlob(const std::string& digest) const;
  // A context with the token and a deadline (0: none, for streams).
  void Prepare(grpc::ClientContext* context, int64_t deadline_ms = 30'000) const {
    PrepareContext(context, channel.token, deadline_ms);
  }
};

// Prints `status` as "stitchlab: CODE: message" to stderr and returns the exit code 1.
int ReportError(const absl::Status& status);

}  // namespace stitchlab::client
