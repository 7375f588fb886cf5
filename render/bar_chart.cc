#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "common/status_macros.h"
#include "render/chart_frame.h"

namespace stitchlab::render {
namespace chart_internal {
namespace {

absl::Status CheckGroup(const BarGroup& g, const std::string& prefix, size_t bars) {
  STITCHLAB_RETURN_IF_ERROR(CheckLength(prefix + ".values", g.values, "series", bars));
  STITCHLAB_RETURN_IF_ERROR(
      CheckInterval(prefix, {{".low", &g.low}, {".high", &g.high}}, "values", bars));
  return CheckFinite(prefix, {{".values", &g.values}, {".low", &g.low}, {".high", &g.high}});
}

absl::Status CheckBarChart(const BarChart& chart) {
  STITCHLAB_RETURN_IF_ERROR(CheckSide("width", chart.width));
  STITCHLAB_RETURN_IF_ERROR(CheckSide("height", chart.height));
  if (chart.series.empty()) return absl::InvalidArgumentError("series: empty");
  if (chart.groups.empty()) return absl::InvalidArgumentError("groups: empty");
  for (const auto& [name, value] :
       {std::pair{"y_min", chart.y_min}, std::pair{"y_max", chart.y_max}}) {
    if (std::isfinite(value)) continue;
    return absl::InvalidArgumentError(absl::StrCat(name, ": ", value, " is not finite"));
  }
  for (size_t i = 0; i < chart.groups.size(); ++i) {
    STITCHLAB_RETURN_IF_ERROR(
        CheckGroup(chart.groups[i], absl::StrCat("groups[", i, "]"), chart.series.size()));
  }
  return absl::OkStatus();
}

// Groups share the plot width equally; a group's bars fill the middle 80 % of its slot.
struct BarSlots {
  Rect plot;
  size_t groups, bars;

  double Slot() const { return plot.w / groups; }
  double Width() const { return 0.8 * Slot() / bars; }
  double Left(size_t g, size_t i) const {
    return plot.x + (g + 0.1) * Slot() + i * Width() + 0.06 * Width();
  }
  double Centre(size_t g, size_t i) const { return Left(g, i) + 0.44 * Width(); }
};

Axis BarYAxis(const BarChart& chart) {
  if (chart.y_max > chart.y_min) return LinearAxis(chart.y_min, chart.y_max, false);
  double lo = 0, hi = 0;
  for (const BarGroup& g : chart.groups) {
    for (const auto* values : {&g.values, &g.low, &g.high}) Extend(*values, lo, hi);
  }
  return LinearAxis(lo, hi, true);
}

double Baseline(const Axis& y) { return y.Map(std::clamp(0.0, y.lo, y.hi)); }

void DrawBars(Canvas& c, const BarChart& chart, const BarSlots& slots, const Axis& y) {
  const double base = Baseline(y), width = 0.88 * slots.Width();
  for (size_t g = 0; g < slots.groups; ++g) {
    for (size_t i = 0; i < slots.bars; ++i) {
      const double top = y.Map(chart.groups[g].values[i]);
      cairo_rectangle(c.cr(), slots.Left(g, i), std::min(top, base), width, std::abs(top - base));
      c.Rgb(SeriesColour(static_cast<int>(i)));
      cairo_fill(c.cr());
    }
  }
}

void DrawErrorBars(Canvas& c, const BarChart& chart, const BarSlots& slots, const Axis& y) {
  const double cap = std::min(14.0, 0.5 * slots.Width()) / 2;
  for (size_t g = 0; g < slots.groups; ++g) {
    const BarGroup& group = chart.groups[g];
    for (size_t i = 0; i < group.low.size(); ++i) {
      if (group.low[i] == group.high[i]) continue;  // an empty interval: no whisker
      const double x = slots.Centre(g, i), low = y.Map(group.low[i]), high = y.Map(group.high[i]);
      c.Line(kInk, 1.5, {x, low}, {x, high});
      c.Line(kInk, 1.5, {x - cap, low}, {x + cap, low});
      c.Line(kInk, 1.5, {x - cap, high}, {x + cap, high});
    }
  }
}

// A fixed y range may cut bars and intervals; caps on the border stay whole.
void DrawBarData(Canvas& c, const BarChart& chart, const BarSlots& slots, const Axis& y) {
  const Rect& plot = slots.plot;
  cairo_save(c.cr());
  cairo_rectangle(c.cr(), plot.x, plot.y, plot.w, plot.h);
  cairo_clip(c.cr());
  DrawBars(c, chart, slots, y);
  c.Line(kAxisGrey, 1, {plot.x, Snap(Baseline(y))}, {plot.x + plot.w, Snap(Baseline(y))});
  cairo_reset_clip(c.cr());
  cairo_rectangle(c.cr(), plot.x, plot.y - 2, plot.w, plot.h + 4);
  cairo_clip(c.cr());
  DrawErrorBars(c, chart, slots, y);
  cairo_restore(c.cr());
}

void DrawGroupLabels(Canvas& c, const BarChart& chart, const BarSlots& slots) {
  c.Font(kLabelSize);
  c.Rgb(kInk);
  for (size_t g = 0; g < slots.groups; ++g) {
    c.Text(chart.groups[g].label, slots.plot.x + (g + 0.5) * slots.Slot(),
           slots.plot.y + slots.plot.h + 7, 0.5, 0);
  }
}

// Points on a 4-pixel grid over every bar and error bar.
std::vector<Point> BarPoints(const BarChart& chart, const BarSlots& slots, const Axis& y) {
  std::vector<Point> points;
  for (size_t g = 0; g < slots.groups; ++g) {
    const BarGroup& group = chart.groups[g];
    for (size_t i = 0; i < slots.bars; ++i) {
      double top = std::min(Baseline(y), y.Map(group.values[i])), bottom = Baseline(y);
      if (!group.high.empty()) top = std::min(top, y.Map(group.high[i]));
      bottom = std::max(bottom, y.Map(group.low.empty() ? group.values[i] : group.low[i]));
      for (double py = top; py <= bottom; py += 4) {
        for (double px = slots.Left(g, i); px <= slots.Left(g, i) + slots.Width(); px += 4) {
          points.push_back({px, py});
        }
      }
    }
  }
  return points;
}

absl::Status DrawBarChart(const BarChart& chart, const PngTarget& target) {
  STITCHLAB_RETURN_IF_ERROR(CheckBarChart(chart));
  Axis x, y = BarYAxis(chart);
  // A legend that would cover bars or not fit goes below the plot, on a taller canvas.
  Canvas probe(chart.width, chart.height);
  Rect plot = PlotArea(probe, chart.title, false, !chart.y_label.empty(), y);
  Place(plot, x, y);
  const bool inside = LegendFitsInside(
      probe, plot, chart.series,
      BarPoints(chart, BarSlots{plot, chart.groups.size(), chart.series.size()}, y));
  const Point legend = LegendSize(probe, chart.series);
  const double below = inside ? 0 : legend.y + 12;
  Canvas c(std::max<int>(chart.width, static_cast<int>(std::ceil(plot.x + legend.x + 10))),
           chart.height + static_cast<int>(std::ceil(below)));
  if (!inside) {
    plot = PlotArea(c, chart.title, false, !chart.y_label.empty(), y);
    plot.h -= below;
    Place(plot, x, y);
  }
  const BarSlots slots{plot, chart.groups.size(), chart.series.size()};
  DrawFrame(c, plot, chart.title, "", chart.y_label);
  DrawYAxis(c, plot, y);
  DrawGroupLabels(c, chart, slots);
  DrawBarData(c, chart, slots, y);
  DrawBorder(c, plot);
  if (inside) {
    DrawLegend(c, plot, chart.series, false, BarPoints(chart, slots, y));
  } else {
    DrawLegendAt(c, {plot.x, plot.y + plot.h + 28}, chart.series, false);
  }
  return c.Write(target);
}

}  // namespace
}  // namespace chart_internal

absl::Status WriteBarChartPng(const BarChart& chart, const std::string& path) {
  return chart_internal::DrawBarChart(chart, PngTarget::File(path));
}

absl::StatusOr<std::string> BarChartPng(const BarChart& chart) {
  std::string png;
  STITCHLAB_RETURN_IF_ERROR(chart_internal::DrawBarChart(chart, PngTarget::Bytes(&png)));
  return png;
}

}  // namespace stitchlab::render
