#pragma once

// `--set PATH=VALUE` overrides of a sweep file (`stitchlab sweep submit|validate`,
// `stitchlab-worker run`): a run of a committed file with some values changed, without an edited
// copy of it. The expanded SweepSpec keeps the file's text unchanged and records each override
// (`overrides`), so the stored sweep says exactly how to regenerate it. docs/sweep-files.md,
// "Overrides".

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "yaml-cpp/yaml.h"

namespace stitchlab {

// One `PATH=VALUE`. PATH is one of
//   name                     the sweep's name;
//   STAGE.FIELD[.FIELD...]   a field of a stage, in the form of parameter keys
//                            (train.train.steps, train.model.eqnet.channels, sample.count);
//   parameters.KEY           a whole parameter entry (parameters.train.train.seed);
// VALUE is YAML (20000, 1.0e-3, true, "{values: [0, 1]}", "{architecture: unet}").
struct SweepOverride {
  std::string path;
  std::string value;
  std::string text;  // "PATH=VALUE" as given
};

// Splits "PATH=VALUE"; an error names the malformed argument.
absl::StatusOr<SweepOverride> ParseOverride(const std::string& text);
absl::StatusOr<std::vector<SweepOverride>> ParseOverrides(const std::vector<std::string>& texts);

// Applies `overrides` in order to the parsed sweep file `root`. The values get null marks, so
// errors in them read "ORIGIN: FIELD: what" without a line of the file. A stage path that a
// `parameters` entry (an axis or a draw) or a `zip` group sweeps is refused: it would win.
absl::Status ApplyOverrides(const std::vector<SweepOverride>& overrides, YAML::Node& root);

}  // namespace stitchlab
