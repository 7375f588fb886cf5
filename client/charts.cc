#include "client/charts.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "common/status_macros.h"

namespace stitchlab::client {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMinSide = 200, kMaxSide = 32767;  // Cairo's image surfaces stop at 32767
constexpr double kTitleSize = 17, kLabelSize = 13, kTickSize = 11, kLegendSize = 12;
constexpr Colour kInk{0.15, 0.15, 0.15}, kAxisGrey{0.45, 0.45, 0.45};
constexpr Colour kGrid{0.88, 0.88, 0.88}, kMinorGrid{0.95, 0.95, 0.95};

struct Point {
  double x, y;
};

struct Rect {
  double x, y, w, h;
  bool Contains(Point p) const { return p.x >= x && p.x <= x + w && p.y >= y && p.y <= y + h; }
};

using Fields = std::initializer_list<std::pair<const char*, const std::vector<double>*>>;

// ---- Validation.

absl::Status CheckSide(const char* name, int value) {
  if (value >= kMinSide && value <= kMaxSide) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrFormat("%s: %d is outside [%d, %d]", name, value, kMinSide, kMaxSide));
}

absl::Status CheckLength(const std::string& field, const std::vector<double>& values,
                         const char* other, size_t length) {
  if (values.size() == length) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat(field, ": length ", values.size(), " != ", other, " length ", length));
}

// An optional interval: both bounds empty, or both as long as the values they bound.
absl::Status CheckInterval(const std::string& prefix, Fields bounds, const char* of,
                           size_t length) {
  bool any = false;
  for (const auto& [name, values] : bounds) any |= !values->empty();
  for (const auto& [name, values] : bounds) {
    if (any) STITCHLAB_RETURN_IF_ERROR(CheckLength(prefix + name, *values, of, length));
  }
  return absl::OkStatus();
}

absl::Status CheckFinite(const std::string& prefix, Fields fields) {
  for (const auto& [name, values] : fields) {
    for (size_t i = 0; i < values->size(); ++i) {
      if (std::isfinite((*values)[i])) continue;
      return absl::InvalidArgumentError(
          absl::StrCat(prefix, name, "[", i, "]: ", (*values)[i], " is not finite"));
    }
  }
  return absl::OkStatus();
}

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

// ---- Axes.

// A linear or log10 axis; `lo` and `hi` are in log10 units when `log`.
struct Axis {
  double lo = 0, hi = 1;
  bool log = false;
  std::vector<double> ticks, minor;  // in data units; minor ticks only on log axes
  double from = 0, to = 1;           // the pixel coordinates of lo and hi

  double Map(double v) const {
    return from + ((log ? std::log10(v) : v) - lo) / (hi - lo) * (to - from);
  }
};

double NiceStep(double span) {
  const double raw = span / 5, magnitude = std::pow(10, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * magnitude;
}

// Ticks at multiples of a 1/2/5 × 10^k step; `extend` widens [lo, hi] to whole steps.
Axis LinearAxis(double lo, double hi, bool extend) {
  if (hi - lo <= 1e-12 * std::max(1.0, std::abs(lo))) {
    const double pad = lo == 0 ? 1 : 0.1 * std::abs(lo);
    lo -= pad;
    hi += pad;
  }
  const double step = NiceStep(hi - lo);
  const double first = extend ? std::floor(lo / step + 1e-9) : std::ceil(lo / step - 1e-9);
  const double last = extend ? std::ceil(hi / step - 1e-9) : std::floor(hi / step + 1e-9);
  Axis axis;
  axis.lo = extend ? first * step : lo;
  axis.hi = extend ? last * step : hi;
  for (double k = first; k <= last; ++k) axis.ticks.push_back(k * step);
  return axis;
}

// Decades, labelled every `stride` decades so that at most 10 are labelled.
Axis LogAxis(double min, double max) {
  const double lo = std::floor(std::log10(min) + 1e-9);
  const double decades = std::max(1.0, std::ceil(std::log10(max) - 1e-9) - lo);
  const double stride = std::ceil(decades / 10);
  Axis axis;
  axis.lo = lo;
  axis.hi = lo + stride * std::ceil(decades / stride);
  axis.log = true;
  for (double k = axis.lo; k <= axis.hi; k += stride) axis.ticks.push_back(std::pow(10, k));
  for (double k = axis.lo; stride == 1 && k < axis.hi; ++k) {
    for (int m = 2; m <= 9; ++m) axis.minor.push_back(m * std::pow(10, k));
  }
  return axis;
}

// "+ 0.0" turns -0 into 0.
std::string TickLabel(double value) { return absl::StrFormat("%g", value + 0.0); }

void Extend(const std::vector<double>& values, double& lo, double& hi) {
  for (double v : values) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
}

// ---- Drawing.

class Canvas {
 public:
  Canvas(int width, int height)
      : width_(width),
        height_(height),
        surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height)),
        cr_(cairo_create(surface_)) {}
  ~Canvas() {
    cairo_destroy(cr_);
    cairo_surface_destroy(surface_);
  }
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  cairo_t* cr() const { return cr_; }
  int width() const { return width_; }
  int height() const { return height_; }

  void Rgb(Colour c, double alpha = 1) { cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha); }
  void Font(double size, bool bold = false) {
    cairo_select_font_face(cr_, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, size);
  }
  double TextWidth(const std::string& text) {
    cairo_text_extents_t extents;
    cairo_text_extents(cr_, text.c_str(), &extents);
    return extents.x_advance;
  }
  // Draws `text` anchored at (x, y): `ax` 0, 0.5, 1 = left, centre, right; `ay` the same for
  // top, middle, bottom of the font's line box.
  void Text(const std::string& text, double x, double y, double ax, double ay, double angle = 0) {
    cairo_font_extents_t font;
    cairo_font_extents(cr_, &font);
    const double width = TextWidth(text);
    cairo_save(cr_);
    cairo_translate(cr_, x, y);
    cairo_rotate(cr_, angle);
    cairo_move_to(cr_, -ax * width, font.ascent - ay * (font.ascent + font.descent));
    cairo_show_text(cr_, text.c_str());
    cairo_restore(cr_);
  }
  void Line(Colour c, double width, Point a, Point b) {
    Rgb(c);
    cairo_set_line_width(cr_, width);
    cairo_move_to(cr_, a.x, a.y);
    cairo_line_to(cr_, b.x, b.y);
    cairo_stroke(cr_);
  }
  absl::Status WritePng(const std::string& path) {
    cairo_status_t status = cairo_status(cr_);
    cairo_surface_flush(surface_);
    if (status == CAIRO_STATUS_SUCCESS) status = cairo_surface_write_to_png(surface_, path.c_str());
    if (status == CAIRO_STATUS_SUCCESS) return absl::OkStatus();
    return absl::InternalError(
        absl::StrCat("writing ", path, ": ", cairo_status_to_string(status)));
  }

 private:
  int width_, height_;
  cairo_surface_t* surface_;
  cairo_t* cr_;
};

// The centre of the pixel row or column containing `v`, for crisp 1-pixel lines.
double Snap(double v) { return std::floor(v) + 0.5; }

// The plot area: room around it for the title, the axis labels and the widest y tick label.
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

// White background, title and axis labels around `plot`.
void DrawFrame(Canvas& c, const Rect& plot, const std::string& title, const std::string& x_label,
               const std::string& y_label) {
  cairo_set_source_rgb(c.cr(), 1, 1, 1);
  cairo_paint(c.cr());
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

// A legend entry per non-empty label, coloured by its index; `line` swatches for line charts.
void DrawLegend(Canvas& c, const Rect& plot, const std::vector<std::string>& labels, bool line,
                const std::vector<Point>& occupied) {
  c.Font(kLegendSize);
  double text_width = 0, rows = 0;
  for (const std::string& label : labels) {
    if (label.empty()) continue;
    text_width = std::max(text_width, c.TextWidth(label));
    ++rows;
  }
  if (rows == 0) return;
  const double pad = 8, row = 18;
  const Rect box = BestCorner(plot, 2 * pad + 26 + text_width, 2 * pad + rows * row - 4, occupied);
  cairo_rectangle(c.cr(), Snap(box.x), Snap(box.y), std::round(box.w), std::round(box.h));
  cairo_set_source_rgba(c.cr(), 1, 1, 1, 0.88);
  cairo_fill_preserve(c.cr());
  c.Rgb(kAxisGrey);
  cairo_set_line_width(c.cr(), 1);
  cairo_stroke(c.cr());
  double y = box.y + pad + (row - 4) / 2;
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i].empty()) continue;
    DrawSwatch(c, SeriesColour(static_cast<int>(i)), line, box.x + pad, y);
    c.Rgb(kInk);
    c.Text(labels[i], box.x + pad + 26, y, 0, 0.5);
    y += row;
  }
}

// ---- Line charts.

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

// ---- Bar charts.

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

}  // namespace

Colour SeriesColour(int index) {
  static constexpr Colour kPalette[] = {{0x4e, 0x79, 0xa7}, {0xf2, 0x8e, 0x2b}, {0xe1, 0x57, 0x59},
                                        {0x76, 0xb7, 0xb2}, {0x59, 0xa1, 0x4f}, {0xed, 0xc9, 0x48},
                                        {0xb0, 0x7a, 0xa1}, {0xff, 0x9d, 0xa7}, {0x9c, 0x75, 0x5f},
                                        {0xba, 0xb0, 0xac}};
  constexpr int kSize = sizeof(kPalette) / sizeof(kPalette[0]);
  const Colour& c = kPalette[(index % kSize + kSize) % kSize];
  return {c.r / 255, c.g / 255, c.b / 255};
}

absl::Status WriteLineChartPng(const LineChart& chart, const std::string& path) {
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
  return c.WritePng(path);
}

absl::Status WriteBarChartPng(const BarChart& chart, const std::string& path) {
  STITCHLAB_RETURN_IF_ERROR(CheckBarChart(chart));
  Canvas c(chart.width, chart.height);
  Axis x, y = BarYAxis(chart);
  const Rect plot = PlotArea(c, chart.title, false, !chart.y_label.empty(), y);
  Place(plot, x, y);
  const BarSlots slots{plot, chart.groups.size(), chart.series.size()};
  DrawFrame(c, plot, chart.title, "", chart.y_label);
  DrawYAxis(c, plot, y);
  DrawGroupLabels(c, chart, slots);
  DrawBarData(c, chart, slots, y);
  DrawBorder(c, plot);
  DrawLegend(c, plot, chart.series, false, BarPoints(chart, slots, y));
  return c.WritePng(path);
}

}  // namespace stitchlab::client
