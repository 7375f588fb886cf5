#pragma once

#include <cairo.h>

#include <string>

#include "absl/status/status.h"

namespace stitchlab::render {

// Where a finished image goes: a PNG file, or PNG bytes in memory (for blobs and HTTP answers;
// cairo_surface_write_to_png_stream, no temporary file).
class PngTarget {
 public:
  static PngTarget File(std::string path) { return PngTarget(std::move(path), nullptr); }
  // `out` must outlive the Write; it is replaced by the image's bytes.
  static PngTarget Bytes(std::string* out) { return PngTarget("", out); }

  // UNAVAILABLE with Cairo's reason when the file cannot be written.
  absl::Status Write(cairo_surface_t* surface) const;
  // The path, or "PNG bytes", for messages.
  std::string name() const { return bytes_ ? "PNG bytes" : path_; }

 private:
  PngTarget(std::string path, std::string* bytes) : path_(std::move(path)), bytes_(bytes) {}
  std::string path_;
  std::string* bytes_;
};

}  // namespace stitchlab::render
