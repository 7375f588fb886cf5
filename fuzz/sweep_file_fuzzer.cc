// libFuzzer target: arbitrary bytes as a sweep file. The parser must never crash, hang or
// accept something it cannot describe; every refusal is INVALID_ARGUMENT naming the file.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "absl/strings/match.h"
#include "sweep/sweep_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  absl::StatusOr<stitchlab::v1::SweepSpec> spec = stitchlab::ParseSweepText(text, "fuzz.yaml");
  if (spec.ok()) {
    std::string bytes;
    if (!spec->SerializeToString(&bytes)) std::abort();
    (void)stitchlab::DescribeTrials(*spec);
    return 0;
  }
  if (spec.status().code() != absl::StatusCode::kInvalidArgument ||
      !absl::StartsWith(spec.status().message(), "fuzz.yaml")) {
    std::fprintf(stderr, "unexpected refusal: %s\n", spec.status().ToString().c_str());
    std::abort();
  }
  return 0;
}
