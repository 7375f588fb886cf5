#include <cmath>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/status_macros.h"
#include "render/chart_frame.h"

namespace stitchlab::render::chart_internal {

absl::Status CheckSide(const char* name, int value) {
  if (value >= kMinSide && value <= kMaxSide) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrFormat("%s: %d is outside [%d, %d]", name, value, kMinSide, kMaxSide));
}

absl::Status CheckLength(const std::string& field, const std::vector<double>& values,
                         const char* other, size_t length) {
  if (values.size() == length) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat(field, ": length ", values.size(), " != ", other, " length ", length));
}

absl::Status CheckInterval(const std::string& prefix, Fields bounds, const char* of,
                           size_t length) {
  bool any = false;
  for (const auto& [name, values] : bounds) any |= !values->empty();
  for (const auto& [name, values] : bounds) {
    if (any) STITCHLAB_RETURN_IF_ERROR(CheckLength(prefix + name, *values, of, length));
  }
  return absl::OkStatus();
}

absl::Status CheckFinite(const std::string& prefix, Fields fields) {
  for (const auto& [name, values] : fields) {
    for (size_t i = 0; i < values->size(); ++i) {
      if (std::isfinite((*values)[i])) continue;
      return absl::InvalidArgumentError(
          absl::StrCat(prefix, name, "[", i, "]: ", (*values)[i], " is not finite"));
    }
  }
  return absl::OkStatus();
}

}  // namespace stitchlab::render::chart_internal
