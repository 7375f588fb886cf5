#pragma once

#include <functional>
#include <string>

#include "absl/status/statusor.h"

namespace stitchlab::worker {

// Cairo writes PNGs to files; runners store them as blobs. Calls `write` with a fresh temporary
// path and returns the bytes it wrote (the file is removed either way).
absl::StatusOr<std::string> PngBytes(const std::function<absl::Status(const std::string&)>& write);

}  // namespace stitchlab::worker
