#pragma once

#include <string>
#include <vector>

namespace stitchlab::render {

// A linear or log10 axis of a plot; `lo` and `hi` are in log10 units when `log`.
struct Axis {
  double lo = 0, hi = 1;
  bool log = false;
  std::vector<double> ticks, minor;  // in data units; minor ticks only on log axes
  double from = 0, to = 1;           // the pixel coordinates of lo and hi

  double Map(double v) const;
};

// Ticks at multiples of a 1/2/5 × 10^k step; `extend` widens [lo, hi] to whole steps. An empty
// range is padded (by 1 around 0, else by 10 %).
Axis LinearAxis(double lo, double hi, bool extend);
// Decades from the one below `min` to the one above `max` (min > 0), labelled every `stride`
// decades so that at most 10 are labelled; minor ticks at 2..9 × 10^k when every decade is.
Axis LogAxis(double min, double max);
// A tick's text ("%g"; never "-0").
std::string TickLabel(double value);
// Widens [lo, hi] to cover `values`.
void Extend(const std::vector<double>& values, double& lo, double& hi);
// The centre of the pixel row or column containing `v`, for crisp 1-pixel lines.
double Snap(double v);

}  // namespace stitchlab::render
