#include "render/axes.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"

namespace stitchlab::render {
namespace {

double NiceStep(double span) {
  const double raw = span / 5, magnitude = std::pow(10, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * magnitude;
}

}  // namespace

double Axis::Map(double v) const {
  return from + ((log ? std::log10(v) : v) - lo) / (hi - lo) * (to - from);
}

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

std::string TickLabel(double value) { return absl::StrFormat("%g", value + 0.0); }  // +0.0: no -0

void Extend(const std::vector<double>& values, double& lo, double& hi) {
  for (double v : values) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
}

double Snap(double v) { return std::floor(v) + 0.5; }

}  // namespace stitchlab::render
