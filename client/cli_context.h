#pragma once

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "rpc/rpc_client.h"
#include "stitchlab/v1/service.grpc.pb.h"

namespace stitchlab::client {

using UserStub = v1::UserService::Stub;

// A unary method of the user service, e.g. &UserStub::ListJobs.
template <typename Request, typename Response>
using UnaryMethod = grpc::Status (UserStub::*)(grpc::ClientContext*, const Request&, Response*);

// What every verb shares: where the coordinator is, the token, the output format.
struct CliContext {
  ChannelOptions channel;
  std::string format = "table";   // table | csv | json
  std::string progress = "auto";  // auto | tty | plain | none (client/progress_log.h)

  absl::StatusOr<std::unique_ptr<UserStub>> Stub() const;
  // Downloads a blob from the coordinator and verifies its digest.
  absl::StatusOr<std::string> FetchBlob(const std::string& digest) const;
  // A context with the token and a deadline (0: none, for streams).
  void Prepare(grpc::ClientContext* context, int64_t deadline_ms = 30'000) const {
    PrepareContext(context, channel.token, deadline_ms);
  }
  // One unary call on `stub` with the token and the default deadline.
  template <typename Request, typename Response>
  absl::Status Call(UserStub& stub, UnaryMethod<Request, Response> method, const Request& request,
                    Response* response) const {
    grpc::ClientContext context;
    Prepare(&context);
    return FromGrpc((stub.*method)(&context, request, response));
  }
  // The same on a connection of its own, for verbs that make a single call.
  template <typename Request, typename Response>
  absl::Status Call(UnaryMethod<Request, Response> method, const Request& request,
                    Response* response) const {
    absl::StatusOr<std::unique_ptr<UserStub>> stub = Stub();
    if (!stub.ok()) return stub.status();
    return Call(**stub, method, request, response);
  }
};

// Prints `status` as "stitchlab: CODE: message" to stderr and returns the exit code 1.
int ReportError(const absl::Status& status);

}  // namespace stitchlab::client
