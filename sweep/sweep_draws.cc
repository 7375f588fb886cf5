#include "sweep/sweep_draws.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "sweep/yaml_to_proto.h"

namespace stitchlab {
namespace sweep_internal {
namespace {

// Uniform in [0, n); n == 0 stands for 2^64. Rejection sampling keeps it unbiased and portable.
uint64_t Below(std::mt19937_64& rng, uint64_t n) {
  if (n == 0) return rng();
  const uint64_t threshold = (0 - n) % n;
  for (;;) {
    const uint64_t r = rng();
    if (r >= threshold) return r % n;
  }
}

double Unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// The shortest "%.Ng" text (N >= 6) of `v` whose value stays within [lo, hi].
std::string DoubleText(double v, double lo, double hi) {
  v = std::clamp(v, lo, hi);
  char buffer[40];
  for (int digits = 6;; ++digits) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", digits, v);
    double back = 0;
    if (digits >= 17 || (absl::SimpleAtod(buffer, &back) && back >= lo && back <= hi)) {
      return buffer;
    }
  }
}

}  // namespace

Drawn DrawValue(const Draw& d, std::mt19937_64& rng) {
  Drawn out;
  out.where.reset(d.setting.key_node);
  switch (d.distribution) {
    case Distribution::kUniform:
      out.text = DoubleText(d.min + (d.max - d.min) * Unit(rng), d.min, d.max);
      break;
    case Distribution::kLogUniform: {
      const double lo = std::log(d.min), hi = std::log(d.max);
      out.text = DoubleText(std::exp(lo + (hi - lo) * Unit(rng)), d.min, d.max);
      break;
    }
    case Distribution::kIntUniform: {
      const uint64_t span = static_cast<uint64_t>(d.int_max) - static_cast<uint64_t>(d.int_min);
      out.text = absl::StrCat(
          static_cast<int64_t>(static_cast<uint64_t>(d.int_min) + Below(rng, span + 1)));
      break;
    }
    case Distribution::kChoice: {
      const YAML::Node& choices = d.choices;
      out.value.reset(choices[Below(rng, choices.size())]);
      out.where.reset(out.value);
      out.text = NodeText(out.value);
      return out;
    }
  }
  out.value = YAML::Node(out.text);
  return out;
}

}  // namespace sweep_internal
}  // namespace stitchlab
