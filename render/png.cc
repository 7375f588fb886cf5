#include "render/png.h"

#include "absl/strings/str_cat.h"

namespace stitchlab::render {
namespace {

cairo_status_t Append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

absl::Status PngTarget::Write(cairo_surface_t* surface) const {
  cairo_surface_flush(surface);
  cairo_status_t status;
  if (bytes_ != nullptr) {
    bytes_->clear();
    status = cairo_surface_write_to_png_stream(surface, Append, bytes_);
  } else {
    status = cairo_surface_write_to_png(surface, path_.c_str());
  }
  if (status == CAIRO_STATUS_SUCCESS) return absl::OkStatus();
  return absl::UnavailableError(
      absl::StrCat("cannot write ", name(), ": ", cairo_status_to_string(status)));
}

}  // namespace stitchlab::render
