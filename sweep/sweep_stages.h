#pragma once

// The `stages` section of a sweep file: parsing it into SweepPlan::stages (names, kinds and
// dependencies checked, bodies kept as written), and the stage facts the rest of the parser needs
// (which keys configure the stage itself, which message a stage's body converts into). Owns the
// stage names and kinds; the fields inside a body are checked when a trial is built
// (sweep/sweep_expand.cc). See sweep/sweep_plan.h for how the parser's parts fit together.

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "google/protobuf/message.h"
#include "stitchlab/v1/sweep.pb.h"
#include "sweep/sweep_plan.h"
#include "yaml-cpp/yaml.h"

namespace stitchlab {
namespace sweep_internal {

// Parses the `stages` section (`key` and its value `node`) into `stages`, which starts empty.
// Errors name `origin` as SweepError does.
absl::Status ParseStages(const std::string& origin, const YAML::Node& key, const YAML::Node& node,
                         std::vector<Stage>* stages);

// The index of the stage called `name`, or -1.
int FindStage(const std::vector<Stage>& stages, const std::string& name);

// The stages' names, comma-separated ("none" when there are none), for error messages.
std::string StageNames(const std::vector<Stage>& stages);

// Keys of a stage body that configure the stage itself rather than its job's config.
const std::vector<std::string>& StageKeys();

// The config message of a stage of `kind` inside `spec`: the stage body converts into it.
google::protobuf::Message* MutableConfig(v1::JobKind kind, v1::JobSpec* spec);

}  // namespace sweep_internal
}  // namespace stitchlab
