#include "sim/cairo_png.h"

#include "absl/strings/str_cat.h"

namespace stitchlab::sim {

absl::Status FinishPng(cairo_t* cr, cairo_surface_t* surface, const std::string& path) {
  cairo_destroy(cr);
  const cairo_status_t written = cairo_surface_write_to_png(surface, path.c_str());
  cairo_surface_destroy(surface);
  if (written != CAIRO_STATUS_SUCCESS) {
    return absl::UnavailableError(
        absl::StrCat("cannot write ", path, ": ", cairo_status_to_string(written)));
  }
  return absl::OkStatus();
}

}  // namespace stitchlab::sim
