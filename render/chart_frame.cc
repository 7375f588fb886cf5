#include "render/chart_frame.h"

#include <algorithm>
#include <cmath>

namespace stitchlab::render::chart_internal {
namespace {

// The corner of `plot` whose `w` × `h` box covers the fewest `occupied` points; top-left on ties.
Rect BestCorner(const Rect& plot, double w, double h, const std::vector<Point>& occupied) {
  const double m = 10, left = plot.x + m, right = plot.x + plot.w - m - w;
  const double top = plot.y + m, bottom = plot.y + plot.h - m - h;
  const Rect corners[] = {
      {left, top, w, h}, {right, top, w, h}, {left, bottom, w, h}, {right, bottom, w, h}};
  auto covered = [&](const Rect& r) {
    return std::count_if(occupied.begin(), occupied.end(), [&](Point p) { return r.Contains(p); });
  };
  return *std::min_element(std::begin(corners), std::end(corners),
                           [&](const Rect& a, const Rect& b) { return covered(a) < covered(b); });
}

void DrawSwatch(Canvas& c, Colour colour, bool line, double x, double y) {
  c.Rgb(colour);
  if (!line) {
    cairo_rectangle(c.cr(), x, y - 5, 20, 10);
    cairo_fill(c.cr());
    return;
  }
  c.Line(colour, 2, {x, y}, {x + 20, y});
  cairo_arc(c.cr(), x + 10, y, 3.5, 0, 2 * kPi);
  cairo_fill(c.cr());
}

}  // namespace

Rect PlotArea(Canvas& c, const std::string& title, bool x_label, bool y_label, const Axis& y) {
  c.Font(kTickSize);
  double tick_width = 0;
  for (double t : y.ticks) tick_width = std::max(tick_width, c.TextWidth(TickLabel(t)));
  const double left = 16 + (y_label ? 22 : 0) + tick_width;
  const double top = title.empty() ? 20 : 46, bottom = 28 + (x_label ? 24 : 0);
  return {left, top, c.width() - left - 26, c.height() - top - bottom};
}

void Place(const Rect& plot, Axis& x, Axis& y) {
  x.from = plot.x;
  x.to = plot.x + plot.w;
  y.from = plot.y + plot.h;
  y.to = plot.y;
}

void DrawFrame(Canvas& c, const Rect& plot, const std::string& title, const std::string& x_label,
               const std::string& y_label) {
  c.Rgb(kInk);
  c.Font(kTitleSize, true);
  c.Text(title, plot.x + plot.w / 2, 14, 0.5, 0);
  c.Font(kLabelSize);
  c.Text(x_label, plot.x + plot.w / 2, c.height() - 6, 0.5, 1);
  c.Text(y_label, 8, plot.y + plot.h / 2, 0.5, 0, -kPi / 2);
}

void DrawYAxis(Canvas& c, const Rect& plot, const Axis& y) {
  c.Font(kTickSize);
  for (double t : y.ticks) {
    const double py = Snap(y.Map(t));
    c.Line(kGrid, 1, {plot.x, py}, {plot.x + plot.w, py});
    c.Line(kAxisGrey, 1, {plot.x - 5, py}, {plot.x, py});
    c.Rgb(kInk);
    c.Text(TickLabel(t), plot.x - 8, py, 1, 0.5);
  }
}

void DrawXAxis(Canvas& c, const Rect& plot, const Axis& x) {
  const double bottom = plot.y + plot.h;
  const bool show_minor = (x.to - x.from) / (x.hi - x.lo) >= 40;  // pixels per decade
  for (size_t i = 0; show_minor && i < x.minor.size(); ++i) {
    const double px = Snap(x.Map(x.minor[i]));
    c.Line(kMinorGrid, 1, {px, plot.y}, {px, bottom});
    c.Line(kAxisGrey, 1, {px, bottom}, {px, bottom + 3});
  }
  c.Font(kTickSize);
  for (double t : x.ticks) {
    const double px = Snap(x.Map(t));
    c.Line(kGrid, 1, {px, plot.y}, {px, bottom});
    c.Line(kAxisGrey, 1, {px, bottom}, {px, bottom + 5});
    c.Rgb(kInk);
    c.Text(TickLabel(t), px, bottom + 7, 0.5, 0);
  }
}

void DrawBorder(Canvas& c, const Rect& plot) {
  c.Rgb(kAxisGrey);
  cairo_set_line_width(c.cr(), 1);
  cairo_rectangle(c.cr(), Snap(plot.x), Snap(plot.y), std::round(plot.w), std::round(plot.h));
  cairo_stroke(c.cr());
}

namespace {

constexpr double kLegendPad = 8, kLegendRow = 18;

void DrawLegendBox(Canvas& c, const Rect& box, const std::vector<std::string>& labels, bool line) {
  cairo_rectangle(c.cr(), Snap(box.x), Snap(box.y), std::round(box.w), std::round(box.h));
  cairo_set_source_rgba(c.cr(), 1, 1, 1, 0.88);
  cairo_fill_preserve(c.cr());
  c.Rgb(kAxisGrey);
  cairo_set_line_width(c.cr(), 1);
  cairo_stroke(c.cr());
  c.Font(kLegendSize);
  double y = box.y + kLegendPad + (kLegendRow - 4) / 2;
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i].empty()) continue;
    DrawSwatch(c, SeriesColour(static_cast<int>(i)), line, box.x + kLegendPad, y);
    c.Rgb(kInk);
    c.Text(labels[i], box.x + kLegendPad + 26, y, 0, 0.5);
    y += kLegendRow;
  }
}

}  // namespace

Point LegendSize(Canvas& c, const std::vector<std::string>& labels) {
  c.Font(kLegendSize);
  double text_width = 0, rows = 0;
  for (const std::string& label : labels) {
    if (label.empty()) continue;
    text_width = std::max(text_width, c.TextWidth(label));
    ++rows;
  }
  if (rows == 0) return {0, 0};
  return {2 * kLegendPad + 26 + text_width, 2 * kLegendPad + rows * kLegendRow - 4};
}

bool LegendFitsInside(Canvas& c, const Rect& plot, const std::vector<std::string>& labels,
                      const std::vector<Point>& occupied) {
  const Point size = LegendSize(c, labels);
  if (size.x == 0) return true;
  if (size.x > plot.w - 20 || size.y > plot.h - 20) return false;
  const Rect box = BestCorner(plot, size.x, size.y, occupied);
  return std::none_of(occupied.begin(), occupied.end(), [&](Point p) { return box.Contains(p); });
}

void DrawLegend(Canvas& c, const Rect& plot, const std::vector<std::string>& labels, bool line,
                const std::vector<Point>& occupied) {
  const Point size = LegendSize(c, labels);
  if (size.x == 0) return;
  DrawLegendBox(c, BestCorner(plot, size.x, size.y, occupied), labels, line);
}

void DrawLegendAt(Canvas& c, Point at, const std::vector<std::string>& labels, bool line) {
  const Point size = LegendSize(c, labels);
  if (size.x == 0) return;
  DrawLegendBox(c, {at.x, at.y, size.x, size.y}, labels, line);
}

}  // namespace stitchlab::render::chart_internal

namespace stitchlab::render {

Colour SeriesColour(int index) {
  static constexpr Colour kPalette[] = {{0x4e, 0x79, 0xa7}, {0xf2, 0x8e, 0x2b}, {0xe1, 0x57, 0x59},
                                        {0x76, 0xb7, 0xb2}, {0x59, 0xa1, 0x4f}, {0xed, 0xc9, 0x48},
                                        {0xb0, 0x7a, 0xa1}, {0xff, 0x9d, 0xa7}, {0x9c, 0x75, 0x5f},
                                        {0xba, 0xb0, 0xac}};
  constexpr int kSize = sizeof(kPalette) / sizeof(kPalette[0]);
  const Colour& c = kPalette[(index % kSize + kSize) % kSize];
  return {c.r / 255, c.g / 255, c.b / 255};
}

}  // namespace stitchlab::render
