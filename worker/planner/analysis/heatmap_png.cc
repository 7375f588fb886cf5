#include "worker/planner/analysis/heatmap_png.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "render/canvas.h"

namespace stitchlab::planner {
namespace {

constexpr int kLeft = 70, kTop = 50, kBottom = 60, kRight = 90;
constexpr int kPlotWidth = 640, kPlotHeight = 420;

// "Inferno"-like ramp from black through purple and orange to pale yellow.
void Colour(double v, double* r, double* g, double* b) {
  v = std::clamp(v, 0.0, 1.0);
  *r = std::min(1.0, 1.6 * v);
  *g = std::clamp(1.6 * v - 0.55, 0.0, 1.0);
  *b = std::clamp(v < 0.45 ? 1.4 * v : 1.1 - 1.5 * (v - 0.45), 0.0, 1.0) * (0.4 + 0.6 * v);
}

void Text(cairo_t* cr, double x, double y, const std::string& text, double align = 0) {
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  cairo_move_to(cr, x - align * extents.width, y);
  cairo_show_text(cr, text.c_str());
}

}  // namespace

absl::Status WriteHeatmapPng(const Heatmap& h, const render::PngTarget& target) {
  if (h.columns < 1 || h.rows < 1 || h.values.size() != static_cast<size_t>(h.columns * h.rows)) {
    return absl::InvalidArgumentError("heatmap: values must hold columns × rows entries");
  }
  const int width = kLeft + kPlotWidth + kRight, height = kTop + kPlotHeight + kBottom;
  render::Canvas canvas(width, height);
  cairo_t* cr = canvas.cr();
  const double cw = static_cast<double>(kPlotWidth) / h.columns;
  const double rh = static_cast<double>(kPlotHeight) / h.rows;
  for (int c = 0; c < h.columns; ++c) {
    const float* column = h.values.data() + static_cast<size_t>(c) * h.rows;
    const float peak = *std::max_element(column, column + h.rows);
    for (int r = 0; r < h.rows; ++r) {
      double red, green, blue;
      Colour(peak > 0 ? column[r] / peak : 0, &red, &green, &blue);
      cairo_set_source_rgb(cr, red, green, blue);
      // Position 0 at the top, as in the paper's figures.
      cairo_rectangle(cr, kLeft + c * cw, kTop + r * rh, cw + 0.5, rh + 0.5);
      cairo_fill(cr);
    }
  }
  if (!h.window.empty()) {
    cairo_set_source_rgb(cr, 0.3, 0.9, 1.0);
    cairo_set_line_width(cr, 1.5);
    for (int edge : {-1, 1}) {
      for (int c = 0; c < h.columns && c < static_cast<int>(h.window.size()); ++c) {
        const double y = kTop + (h.rows / 2.0 + edge * h.window[c] / 2.0) * rh;
        c == 0 ? cairo_move_to(cr, kLeft + c * cw, y) : cairo_line_to(cr, kLeft + c * cw, y);
        cairo_line_to(cr, kLeft + (c + 1) * cw, y);
      }
      cairo_stroke(cr);
    }
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, kLeft, kTop, kPlotWidth, kPlotHeight);
  cairo_stroke(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 12);
  for (int i = 0; i <= 4; ++i) {
    const int step = (h.columns - 1) * i / 4, pos = (h.rows - 1) * i / 4;
    const double x = kLeft + (step + 0.5) * cw, y = kTop + (pos + 0.5) * rh;
    cairo_move_to(cr, x, kTop + kPlotHeight);
    cairo_line_to(cr, x, kTop + kPlotHeight + 5);
    cairo_move_to(cr, kLeft - 5, y);
    cairo_line_to(cr, kLeft, y);
    cairo_stroke(cr);
    Text(cr, x, kTop + kPlotHeight + 18, absl::StrCat(step), 0.5);
    Text(cr, kLeft - 8, y + 4, absl::StrCat(pos), 1);
  }
  cairo_set_font_size(cr, 14);
  Text(cr, kLeft + kPlotWidth / 2.0, height - 18, h.x_label, 0.5);
  cairo_save(cr);
  cairo_translate(cr, 22, kTop + kPlotHeight / 2.0);
  cairo_rotate(cr, -M_PI / 2);
  Text(cr, 0, 0, h.y_label, 0.5);
  cairo_restore(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, 16);
  Text(cr, kLeft, kTop - 18, h.title);
  // Colour bar: 0 (bottom) to the column's peak (top).
  const int bar_x = kLeft + kPlotWidth + 25;
  for (int i = 0; i < kPlotHeight; ++i) {
    double red, green, blue;
    Colour(1.0 - static_cast<double>(i) / kPlotHeight, &red, &green, &blue);
    cairo_set_source_rgb(cr, red, green, blue);
    cairo_rectangle(cr, bar_x, kTop + i, 16, 1.5);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11);
  Text(cr, bar_x + 20, kTop + 8, "peak");
  Text(cr, bar_x + 20, kTop + kPlotHeight, "0");
  return canvas.Write(target);
}

}  // namespace stitchlab::planner
