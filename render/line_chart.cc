#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "render/chart_frame.h"

namespace stitchlab::render {
namespace chart_internal {
namespace {

absl::Status CheckSeries(const Series& s, const std::string& prefix, bool log_x) {
  if (s.x.empty()) return absl::InvalidArgumentError(prefix + ".x: empty");
  STITCHLAB_RETURN_IF_ERROR(CheckLength(prefix + ".y", s.y, "x", s.x.size()));
  STITCHLAB_RETURN_IF_ERROR(
      CheckInterval(prefix, {{".y_low", &s.y_low}, {".y_high", &s.y_high}}, "y", s.y.size()));
  STITCHLAB_RETURN_IF_ERROR(CheckFinite(
      prefix, {{".x", &s.x}, {".y", &s.y}, {".y_low", &s.y_low}, {".y_high", &s.y_high}}));
  for (size_t i = 0; log_x && i < s.x.size(); ++i) {
    if (s.x[i] > 0) continue;
    return absl::InvalidArgumentError(
        absl::StrCat(prefix, ".x[", i, "]: ", s.x[i], " is not positive (log_x)"));
  }
  return absl::OkStatus();
}

absl::Status CheckLineChart(const LineChart& chart) {
  STITCHLAB_RETURN_IF_ERROR(CheckSide("width", chart.width));
  STITCHLAB_RETURN_IF_ERROR(CheckSide("height", chart.height));
  if (chart.series.empty()) return absl::InvalidArgumentError("series: empty");
  for (size_t i = 0; i < chart.series.size(); ++i) {
    STITCHLAB_RETURN_IF_ERROR(
        CheckSeries(chart.series[i], absl::StrCat("series[", i, "]"), chart.log_x));
  }
  return absl::OkStatus();
}

Axis LineXAxis(const LineChart& chart) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Series& s : chart.series) Extend(s.x, lo, hi);
  return chart.log_x ? LogAxis(lo, hi) : LinearAxis(lo, hi, true);
}

Axis LineYAxis(const LineChart& chart) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Series& s : chart.series) {
    for (const auto* values : {&s.y, &s.y_low, &s.y_high}) Extend(*values, lo, hi);
  }
  return LinearAxis(lo, hi, true);
}

// The points (xs[i], ys[i]) in pixels, ordered by x.
std::vector<Point> Polyline(const std::vector<double>& xs, const std::vector<double>& ys,
                            const Axis& x, const Axis& y) {
  std::vector<Point> points;
  for (size_t i = 0; i < xs.size(); ++i) points.push_back({x.Map(xs[i]), y.Map(ys[i])});
  std::stable_sort(points.begin(), points.end(), [](Point a, Point b) { return a.x < b.x; });
  return points;
}

// Points along `line`, at most 4 pixels apart.
void Sample(const std::vector<Point>& line, std::vector<Point>& out) {
  for (size_t i = 0; i < line.size(); ++i) {
    const Point p = line[i], q = line[i > 0 ? i - 1 : 0];
    const int steps = static_cast<int>(std::hypot(p.x - q.x, p.y - q.y) / 4);
    for (int k = 1; k < steps; ++k) {
      out.push_back({q.x + (p.x - q.x) * k / steps, q.y + (p.y - q.y) * k / steps});
    }
    out.push_back(p);
  }
}

void DrawBand(Canvas& c, const Series& s, const Axis& x, const Axis& y, Colour colour) {
  if (s.y_low.empty()) return;
  std::vector<Point> outline = Polyline(s.x, s.y_high, x, y);
  const std::vector<Point> low = Polyline(s.x, s.y_low, x, y);
  outline.insert(outline.end(), low.rbegin(), low.rend());
  cairo_new_path(c.cr());
  for (Point p : outline) cairo_line_to(c.cr(), p.x, p.y);
  cairo_close_path(c.cr());
  c.Rgb(colour, 0.2);
  cairo_fill(c.cr());
}

void DrawLine(Canvas& c, const Series& s, const Axis& x, const Axis& y, Colour colour) {
  cairo_t* cr = c.cr();
  const std::vector<Point> line = Polyline(s.x, s.y, x, y);
  cairo_new_path(cr);
  for (Point p : line) cairo_line_to(cr, p.x, p.y);
  c.Rgb(colour);
  cairo_set_line_width(cr, 2);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_stroke(cr);
  if (line.size() > (x.to - x.from) / 8) return;  // markers closer than 8 pixels would merge
  for (Point p : line) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, p.x, p.y, 3.5, 0, 2 * kPi);
  }
  cairo_fill(cr);
}

// Bands first, so that no band covers a line; returns points along the lines and band edges.
std::vector<Point> DrawSeries(Canvas& c, const LineChart& chart, const Axis& x, const Axis& y) {
  std::vector<Point> occupied;
  for (size_t i = 0; i < chart.series.size(); ++i) {
    const Series& s = chart.series[i];
    DrawBand(c, s, x, y, SeriesColour(static_cast<int>(i)));
    for (const auto* ys : {&s.y, &s.y_low, &s.y_high}) {
      if (!ys->empty()) Sample(Polyline(s.x, *ys, x, y), occupied);
    }
  }
  for (size_t i = 0; i < chart.series.size(); ++i) {
    DrawLine(c, chart.series[i], x, y, SeriesColour(static_cast<int>(i)));
  }
  return occupied;
}

absl::Status DrawLineChart(const LineChart& chart, const PngTarget& target) {
  STITCHLAB_RETURN_IF_ERROR(CheckLineChart(chart));
  Canvas c(chart.width, chart.height);
  Axis x = LineXAxis(chart), y = LineYAxis(chart);
  const Rect plot = PlotArea(c, chart.title, !chart.x_label.empty(), !chart.y_label.empty(), y);
  Place(plot, x, y);
  DrawFrame(c, plot, chart.title, chart.x_label, chart.y_label);
  DrawXAxis(c, plot, x);
  DrawYAxis(c, plot, y);
  DrawBorder(c, plot);
  std::vector<std::string> labels;
  for (const Series& s : chart.series) labels.push_back(s.label);
  DrawLegend(c, plot, labels, true, DrawSeries(c, chart, x, y));
  return c.Write(target);
}

}  // namespace
}  // namespace chart_internal

absl::Status WriteLineChartPng(const LineChart& chart, const std::string& path) {
  return chart_internal::DrawLineChart(chart, PngTarget::File(path));
}

absl::StatusOr<std::string> LineChartPng(const LineChart& chart) {
  std::string png;
  STITCHLAB_RETURN_IF_ERROR(chart_internal::DrawLineChart(chart, PngTarget::Bytes(&png)));
  return png;
}

}  // namespace stitchlab::render
