#pragma once

// The random draws of a sweep file's distribution parameters: one value of a Draw (uniform,
// log_uniform, int_uniform or choice) from the sweep's generator. The draws are portable: the
// same seed gives the same values on every platform and standard library, since only the raw
// std::mt19937_64 stream is used, never the library's distributions. The order of the draws, and
// so the generator's state, is up to the caller (sweep/sweep_expand.cc). See
// sweep/sweep_plan.h for how the parser's parts fit together.

#include <random>
#include <string>

#include "sweep/sweep_plan.h"
#include "yaml-cpp/yaml.h"

namespace stitchlab {
namespace sweep_internal {

// One drawn value: `value` replaces the setting's field, `where` locates it in the file and
// `text` is the trial's param.
struct Drawn {
  YAML::Node value;
  YAML::Node where;
  std::string text;
};

// Draws a value of `d`. A number is the shortest text of at least 6 significant digits that stays
// within [min, max]; a choice is one of the listed nodes, as written.
Drawn DrawValue(const Draw& d, std::mt19937_64& rng);

}  // namespace sweep_internal
}  // namespace stitchlab
