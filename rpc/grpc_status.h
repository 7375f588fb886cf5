#pragma once

// The one mapping between absl::Status (what the libraries return) and grpc::Status (what
// crosses the wire): the same code and message in both directions.

#include "absl/status/status.h"
#include "grpcpp/support/status.h"

namespace stitchlab {

grpc::Status ToGrpc(const absl::Status& status);
absl::Status FromGrpc(const grpc::Status& status);

}  // namespace stitchlab
