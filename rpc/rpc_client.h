#pragma once

#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "grpcpp/channel.h"
#include "grpcpp/client_context.h"
#include "grpcpp/support/status.h"
#include "rpc/grpc_status.h"  // FromGrpc, for the callers of these channels

namespace stitchlab {

struct ChannelOptions {
  std::string address;        // HOST:PORT of the coordinator.
  std::string token;          // bearer token sent with every call.
  std::string tls_ca_path;    // set: TLS, trusting this CA for the server certificate.
  std::string tls_cert_path;  // optional client certificate (mutual TLS).
  std::string tls_key_path;
};

// A channel to the coordinator, plaintext or TLS as the options say.
absl::StatusOr<std::shared_ptr<grpc::Channel>> MakeChannel(const ChannelOptions& options);

// Puts the bearer token and a deadline on a call.
void PrepareContext(grpc::ClientContext* context, const std::string& token, int64_t deadline_ms);

}  // namespace stitchlab
