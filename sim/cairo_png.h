#pragma once

#include <cairo.h>

#include <string>

#include "absl/status/status.h"

namespace stitchlab::sim {

// Ends a figure: destroys `cr`, writes `surface` to `path` as PNG and destroys it. UNAVAILABLE
// with Cairo's reason when the file cannot be written. Takes ownership of both.
absl::Status FinishPng(cairo_t* cr, cairo_surface_t* surface, const std::string& path);

}  // namespace stitchlab::sim
