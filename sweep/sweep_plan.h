#pragma once

// The parsed form of a sweep file between its YAML and its expanded trials (SweepPlan), and the
// error format every part of the sweep-file parser shares. Internal to the parser:
//   sweep/sweep_file.cc    drives the parts below in order (ParseSweepText is the entry point);
//   sweep/sweep_stages.cc  fills SweepPlan::stages from the `stages` section;
//   sweep/sweep_params.cc  fills the axes, fixed values, draws, seed and count from the
//                           `parameters`, `zip` and `random` sections;
//   sweep/sweep_draws.cc   draws one random value of a distribution parameter;
//   sweep/sweep_expand.cc  expands a SweepPlan into trials and checks the pipeline.

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "stitchlab/v1/sweep.pb.h"
#include "yaml-cpp/yaml.h"

namespace stitchlab {
namespace sweep_internal {

// A top-level key of the sweep file and its value, as written.
using Section = std::pair<YAML::Node, YAML::Node>;

// An absl::InvalidArgumentError reading "ORIGIN:LINE:COL: FIELD: what" (LINE and COL 1-based);
// a null mark leaves out ":LINE:COL" and an empty field leaves out "FIELD: ".
inline absl::Status SweepError(const std::string& origin, const YAML::Mark& mark,
                               const std::string& field, const std::string& what) {
  std::string where = origin;
  if (mark.line >= 0) absl::StrAppend(&where, ":", mark.line + 1, ":", mark.column + 1);
  return absl::InvalidArgumentError(
      absl::StrCat(where, ": ", field.empty() ? "" : field + ": ", what));
}

// The structs below hold YAML::Node handles into the parsed file. They are only ever constructed
// or copy-constructed: assigning to a bound YAML::Node rebinds the node it aliases in the tree.
struct Stage {
  std::string name;
  YAML::Node key;   // the stage's name as written, for its line
  YAML::Node body;  // as written; each trial applies its settings to a clone
  v1::JobKind kind = v1::JOB_KIND_UNSPECIFIED;
  std::vector<std::string> after;
};

// A "<stage>.<field path>" key of the parameters or zip sections.
struct Setting {
  std::string key;
  size_t stage = 0;  // index into SweepPlan::stages
  std::vector<std::string> field;
  YAML::Node key_node;
};

// A grid axis: one `values` parameter, or a zip group of paired lists.
struct Axis {
  YAML::Mark mark;
  std::vector<Setting> settings;
  std::vector<YAML::Node> lists;  // lists[k] holds the values of settings[k]
  size_t size = 0;
};

enum class Distribution { kUniform, kLogUniform, kIntUniform, kChoice };

// A parameter with a distribution: one value is drawn for it in each trial.
struct Draw {
  Setting setting;
  Distribution distribution = Distribution::kUniform;
  double min = 0, max = 0;
  int64_t int_min = 0, int_max = 0;
  YAML::Node choices;
};

// A parameter with a single `value`, the same in every trial.
struct Fixed {
  Setting setting;
  YAML::Node value;
};

// Everything a sweep file says, checked, before it is expanded into trials.
struct SweepPlan {
  std::vector<Stage> stages;  // in file order
  std::vector<Axis> axes;     // in file order, the last varying fastest
  std::vector<Fixed> fixed;
  std::vector<Draw> draws;
  uint64_t seed = 0;  // random.seed
  int64_t count = 1;  // random.count: the trials drawn at each grid point
};

}  // namespace sweep_internal
}  // namespace stitchlab
