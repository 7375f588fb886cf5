#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "render/png.h"

namespace stitchlab::planner {

struct Heatmap {
  std::string title;
  std::string x_label;        // e.g. "denoising step"
  std::string y_label;        // e.g. "position"
  int columns = 0;            // x: one column per step
  int rows = 0;               // y: one row per position
  std::vector<float> values;  // column-major: values[c * rows + r]; shown normalised per column
  std::vector<int> window;    // optional, per column: a centred band of this height is outlined
};

// Writes the heat map as PNG (Cairo): per-column normalised magnitudes on a dark-to-bright
// scale, axes with ticks and labels, a title, a colour bar, and the optional window outline; to a
// file or to bytes.
absl::Status WriteHeatmapPng(const Heatmap& heatmap, const render::PngTarget& target);

}  // namespace stitchlab::planner
