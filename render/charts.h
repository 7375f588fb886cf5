#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "render/canvas.h"

namespace stitchlab::render {

// PNG charts drawn with Cairo for reports: a white background, title, axis labels, "nice" ticks,
// light grey grid lines and a legend in the corner of the plot area that covers the least data
// (a bar chart's legend that would cover bars or is too wide goes below the plot instead, on a
// canvas taller, and if need be wider, than the chart's width × height).

// One line of a line chart.
struct Series {
  std::string label;                  // legend entry
  std::vector<double> x, y;           // same length
  std::vector<double> y_low, y_high;  // optional confidence band (same length as y, or empty)
};

struct LineChart {
  std::string title, x_label, y_label;
  bool log_x = false;  // log10 x axis (all x > 0)
  std::vector<Series> series;
  int width = 900, height = 560;
};

// One group of bars on the x axis, e.g. one metric.
struct BarGroup {
  std::string label;           // e.g. "completion"
  std::vector<double> values;  // one value per bar series (same order as BarChart::series)
  // Optional 95 % interval per bar (empty: no error bars; low == high: none on that bar).
  std::vector<double> low, high;
};

struct BarChart {
  std::string title, y_label;
  std::vector<std::string> series;  // legend: one entry per bar within a group
  std::vector<BarGroup> groups;
  double y_min = 0, y_max = 0;  // y_max <= y_min: automatic from the data (and intervals)
  int width = 900, height = 560;
};

// Charts as a PNG file or as PNG bytes (render/line_chart.cc, render/bar_chart.cc). Invalid input
// gives InvalidArgumentError naming the field ("series[1].y: length 3 != x length 4"); a file
// that cannot be written gives UnavailableError with Cairo's status string.
absl::Status WriteLineChartPng(const LineChart& chart, const std::string& path);
absl::StatusOr<std::string> LineChartPng(const LineChart& chart);
absl::Status WriteBarChartPng(const BarChart& chart, const std::string& path);
absl::StatusOr<std::string> BarChartPng(const BarChart& chart);

// The colour of series `index`: a qualitative palette (Tableau 10) that cycles.
Colour SeriesColour(int index);

}  // namespace stitchlab::render
