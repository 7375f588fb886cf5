#pragma once

#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "stitchlab/v1/dataset.pb.h"

namespace stitchlab {

// Parses a Dataset blob and checks that its arrays agree with each other before anything
// indexes into them: state_dim in [1, 64]; every trajectory has length ≥ 1 and exactly
// length × state_dim finite states; primitives are sorted, distinct and in
// [0, primitive_universe). Errors are DATA_LOSS, prefixed with `what` (e.g. "train: input
// 'dataset'") and naming the trajectory and field: "... trajectories[3].states: 126 floats,
// expected length 64 × state_dim 2 = 128".
absl::StatusOr<v1::Dataset> ParseDataset(std::string_view bytes, absl::string_view what);

// The same checks on a parsed message.
absl::Status CheckDataset(const v1::Dataset& dataset, absl::string_view what);

}  // namespace stitchlab
