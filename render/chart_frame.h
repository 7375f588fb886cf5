#pragma once

// The parts the line and bar charts share (line_chart.cc, bar_chart.cc): style,
// the checks of their fields, the plot area and the frame, axes and legend drawn around it.

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "render/axes.h"
#include "render/canvas.h"
#include "render/charts.h"

namespace stitchlab::render::chart_internal {

inline constexpr int kMinSide = 200, kMaxSide = 32767;  // Cairo's image surfaces stop at 32767
inline constexpr double kTitleSize = 17, kLabelSize = 13, kTickSize = 11, kLegendSize = 12;
inline constexpr Colour kInk{0.15, 0.15, 0.15}, kAxisGrey{0.45, 0.45, 0.45};
inline constexpr Colour kGrid{0.88, 0.88, 0.88}, kMinorGrid{0.95, 0.95, 0.95};

using Fields = std::initializer_list<std::pair<const char*, const std::vector<double>*>>;

// ---- Checks (chart_checks.cc): InvalidArgumentError naming the field.
absl::Status CheckSide(const char* name, int value);
absl::Status CheckLength(const std::string& field, const std::vector<double>& values,
                         const char* other, size_t length);
// An optional interval: both bounds empty, or both as long as the values they bound.
absl::Status CheckInterval(const std::string& prefix, Fields bounds, const char* of, size_t length);
absl::Status CheckFinite(const std::string& prefix, Fields fields);

// ---- Frame (chart_frame.cc).
// The plot area: room around it for the title, the axis labels and the widest y tick label.
Rect PlotArea(Canvas& c, const std::string& title, bool x_label, bool y_label, const Axis& y);
// Maps the axes onto the plot area's pixels.
void Place(const Rect& plot, Axis& x, Axis& y);
// Title and axis labels around `plot`.
void DrawFrame(Canvas& c, const Rect& plot, const std::string& title, const std::string& x_label,
               const std::string& y_label);
void DrawYAxis(Canvas& c, const Rect& plot, const Axis& y);
void DrawXAxis(Canvas& c, const Rect& plot, const Axis& x);
void DrawBorder(Canvas& c, const Rect& plot);
// A legend entry per non-empty label, coloured by its index, in the corner of the plot that
// covers the fewest `occupied` points; `line` swatches for line charts.
void DrawLegend(Canvas& c, const Rect& plot, const std::vector<std::string>& labels, bool line,
                const std::vector<Point>& occupied);
// The legend's box size (w, h) for `labels` in the legend font.
Point LegendSize(Canvas& c, const std::vector<std::string>& labels);
// Whether the legend fits inside `plot` without covering any `occupied` point.
bool LegendFitsInside(Canvas& c, const Rect& plot, const std::vector<std::string>& labels,
                      const std::vector<Point>& occupied);
// The legend in the box whose top-left corner is `at` (a legend drawn outside the plot).
void DrawLegendAt(Canvas& c, Point at, const std::vector<std::string>& labels, bool line);

}  // namespace stitchlab::render::chart_internal
